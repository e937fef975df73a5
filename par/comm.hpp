#pragma once
// The processes of one run and the few collective operations the solvers need.
//
// Why so few: the solvers own their decompositions (the SPH's slabs and halo, sim/sph/halo.hpp;
// the FE's slabs of element columns, sim/fe/solver_share.cpp) and need only these operations
// to exchange halos, agree on the time step and on failures, and share small per-item lists.
// Every value is computed by exactly one rank, with the operations, operands and order of a
// one-rank run, and copied to the others: results are bit for bit those of one rank on any
// rank count (docs/mpi.md). Rank 0 writes. Every rank still holds the whole model's arrays
// (memory does not shrink with the ranks).
//
// Contract: Comm is cheap to copy; a default Comm is one rank and needs no MPI. Comm::world()
// is the MPI world when a Session started MPI, else one rank. Every collective must be called
// by every rank in the same order (MPI's rule); a rank that fails calls abort().
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace hvi::par {

// What one rank's collectives and messages moved, and the wall time spent in them (the
// transfers, and the waits for slower ranks: the imbalance shows here). A run reports it in
// summary.json (`exchange`, docs/mpi.md): the measured exchange volume per step.
struct Traffic {
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t calls = 0;
  double seconds = 0.0;
};

class Comm {
 public:
  Comm() = default;  // one rank

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool serial() const { return size_ == 1; }

  // all = the ranks' `mine` concatenated in rank order; counts[r] values come from rank r
  // (counts has size() entries, mine has counts[rank()] values, all their sum).
  void allgatherv(std::span<const double> mine, std::span<const std::size_t> counts,
                  std::span<double> all) const;
  // Point to point, for the exchanges between two neighbouring shares.
  void send(int to, std::span<const double> values, int tag) const;
  void receive(int from, std::span<double> values, int tag) const;
  // Bitwise OR of the ranks' flags (a stop request, a checkpoint due).
  unsigned bit_or(unsigned flags) const;
  double sum(double value) const;
  // Element-wise reductions in place over every rank's `values` (the same size everywhere).
  // Minimum and maximum are exact, and so is a sum of integers below 2^53: their results do not
  // depend on the order of the ranks.
  void min_in_place(std::span<double> values) const { reduce_in_place(values, Reduction::min); }
  void max_in_place(std::span<double> values) const { reduce_in_place(values, Reduction::max); }
  void sum_in_place(std::span<double> values) const { reduce_in_place(values, Reduction::sum); }
  // Personalised exchange: `send` holds the values for each rank back to back, send_counts[r]
  // of them for rank r (send_counts[rank()] must be 0). On return `received` holds what each
  // rank sent to this one, in rank order, received_counts[r] values from rank r. The caller
  // keeps the buffers from call to call (no allocation once they are large enough).
  void alltoallv(std::span<const double> send, std::span<const std::size_t> send_counts,
                 std::vector<double>& received, std::vector<std::size_t>& received_counts) const;
  // Rank `root`'s text, on every rank.
  std::string broadcast(const std::string& text, int root) const;
  void barrier() const;
  // Ends every rank of the run with this exit code (a rank that cannot go on while the
  // others wait for it in a collective).
  [[noreturn]] void abort(int code) const;
  // This rank's traffic so far (every copy of a Session's world shares one count; a one-rank
  // Comm moves nothing).
  Traffic traffic() const { return traffic_ ? *traffic_ : Traffic{}; }

 private:
  friend class Session;
  enum class Reduction { min, max, sum };
  void reduce_in_place(std::span<double> values, Reduction op) const;
  void count(std::size_t sent_values, std::size_t received_values, double seconds) const;
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
  std::shared_ptr<Traffic> traffic_;
};

// Starts MPI when the process was launched by mpirun (Open MPI's or PMIx's environment),
// and only then: the same binary runs serially without it, and its tests and fuzzers never
// touch MPI. Finalises MPI when destroyed. One per process (main owns it).
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  Comm world() const { return world_; }
  // Whether this build links MPI (HVI_WITH_MPI) at all.
  static bool available();

 private:
  Comm world_;
};

// Splits `weights` (one per item, in their fixed order) into `parts` contiguous ranges of
// nearly equal weight: range r is [bounds[r], bounds[r + 1]). Deterministic, so every rank
// computes the same split from the same weights.
std::vector<std::size_t> split_by_weight(std::span<const double> weights, int parts);
// The same with range r taking shares[r] of the total (shares >= 0, summing to about 1; the
// last range takes what is left).
std::vector<std::size_t> split_by_shares(std::span<const double> weights,
                                         std::span<const double> shares);

}  // namespace hvi::par
