#include "par/comm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#ifdef HVI_WITH_MPI
// The C API only: no C++ bindings (deprecated, and a library more to link).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace hvi::par {
namespace {

[[noreturn]] void no_mpi() {
  throw std::logic_error("par::Comm: a collective over several ranks in a build without MPI");
}

#ifdef HVI_WITH_MPI
bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// MPI counts are int: a share beyond 2^31 values is refused rather than truncated.
int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(2147483647))
    throw std::length_error("par::Comm: more than 2^31 values in one exchange");
  return static_cast<int>(n);
}
#endif

#ifdef HVI_WITH_MPI
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
#endif

}  // namespace

void Comm::count(std::size_t sent_values, std::size_t received_values, double seconds) const {
  if (!traffic_) return;
  traffic_->bytes_sent += sent_values * sizeof(double);
  traffic_->bytes_received += received_values * sizeof(double);
  traffic_->calls += 1;
  traffic_->seconds += seconds;
}

void Comm::allgatherv(std::span<const double> mine, std::span<const std::size_t> counts,
                      std::span<double> all) const {
  if (counts.size() != static_cast<std::size_t>(size_) ||
      counts[static_cast<std::size_t>(rank_)] != mine.size())
    throw std::invalid_argument("par::Comm::allgatherv: counts do not match the ranks");
  std::size_t total = 0;
  for (std::size_t c : counts) total += c;
  if (total != all.size()) throw std::invalid_argument("par::Comm::allgatherv: wrong output size");
  if (size_ == 1) {
    std::copy(mine.begin(), mine.end(), all.begin());
    return;
  }
#ifdef HVI_WITH_MPI
  std::vector<int> n(counts.size()), at(counts.size());
  std::size_t offset = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    n[r] = as_count(counts[r]);
    at[r] = as_count(offset);
    offset += counts[r];
  }
  const auto t0 = std::chrono::steady_clock::now();
  MPI_Allgatherv(mine.data(), n[static_cast<std::size_t>(rank_)], MPI_DOUBLE, all.data(), n.data(),
                 at.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  count(mine.size() * static_cast<std::size_t>(size_ - 1), total - mine.size(), seconds_since(t0));
#else
  no_mpi();
#endif
}

void Comm::send(int to, std::span<const double> values, int tag) const {
#ifdef HVI_WITH_MPI
  if (mpi_) {
    const auto t0 = std::chrono::steady_clock::now();
    MPI_Send(values.data(), as_count(values.size()), MPI_DOUBLE, to, tag, MPI_COMM_WORLD);
    count(values.size(), 0, seconds_since(t0));
    return;
  }
#endif
  (void)to, (void)values, (void)tag;
  no_mpi();
}

void Comm::receive(int from, std::span<double> values, int tag) const {
#ifdef HVI_WITH_MPI
  if (mpi_) {
    const auto t0 = std::chrono::steady_clock::now();
    MPI_Recv(values.data(), as_count(values.size()), MPI_DOUBLE, from, tag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    count(0, values.size(), seconds_since(t0));
    return;
  }
#endif
  (void)from, (void)values, (void)tag;
  no_mpi();
}

unsigned Comm::bit_or(unsigned flags) const {
  if (size_ == 1) return flags;
#ifdef HVI_WITH_MPI
  unsigned all = 0;
  const auto t0 = std::chrono::steady_clock::now();
  MPI_Allreduce(&flags, &all, 1, MPI_UNSIGNED, MPI_BOR, MPI_COMM_WORLD);
  count(0, 0, seconds_since(t0));
  return all;
#else
  no_mpi();
#endif
}

double Comm::sum(double value) const {
  if (size_ == 1) return value;
#ifdef HVI_WITH_MPI
  double all = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  MPI_Allreduce(&value, &all, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  count(0, 0, seconds_since(t0));
  return all;
#else
  no_mpi();
#endif
}

void Comm::reduce_in_place(std::span<double> values, Reduction op) const {
  if (size_ == 1) return;
#ifdef HVI_WITH_MPI
  const auto t0 = std::chrono::steady_clock::now();
  const MPI_Op mpi_op = op == Reduction::min ? MPI_MIN : op == Reduction::max ? MPI_MAX : MPI_SUM;
  MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_DOUBLE, mpi_op,
                MPI_COMM_WORLD);
  count(values.size(), values.size(), seconds_since(t0));
#else
  (void)values, (void)op;
  no_mpi();
#endif
}

void Comm::alltoallv(std::span<const double> send, std::span<const std::size_t> send_counts,
                     std::vector<double>& received,
                     std::vector<std::size_t>& received_counts) const {
  const auto ranks = static_cast<std::size_t>(size_);
  const auto me = static_cast<std::size_t>(rank_);
  if (send_counts.size() != ranks || send_counts[me] != 0)
    throw std::invalid_argument("par::Comm::alltoallv: one count a rank, none to itself");
  std::size_t out_total = 0;
  for (std::size_t c : send_counts) out_total += c;
  if (out_total != send.size())
    throw std::invalid_argument("par::Comm::alltoallv: counts do not match the buffer");
  received_counts.assign(ranks, 0);
  received.clear();
  if (size_ == 1) return;
#ifdef HVI_WITH_MPI
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<int> out_n(ranks), in_n(ranks), out_at(ranks), in_at(ranks);
  for (std::size_t r = 0; r < ranks; ++r) out_n[r] = as_count(send_counts[r]);
  MPI_Alltoall(out_n.data(), 1, MPI_INT, in_n.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::size_t out_at_r = 0, in_total = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    out_at[r] = as_count(out_at_r), in_at[r] = as_count(in_total);
    out_at_r += send_counts[r];
    received_counts[r] = static_cast<std::size_t>(in_n[r]);
    in_total += received_counts[r];
  }
  received.resize(in_total);
  MPI_Alltoallv(send.data(), out_n.data(), out_at.data(), MPI_DOUBLE, received.data(), in_n.data(),
                in_at.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  count(out_total, in_total, seconds_since(t0));
#else
  no_mpi();
#endif
}

std::string Comm::broadcast(const std::string& text, int root) const {
  if (size_ == 1) return text;
#ifdef HVI_WITH_MPI
  const auto t0 = std::chrono::steady_clock::now();
  int n = rank_ == root ? as_count(text.size()) : 0;
  MPI_Bcast(&n, 1, MPI_INT, root, MPI_COMM_WORLD);
  std::string out = rank_ == root ? text : std::string(static_cast<std::size_t>(n), '\0');
  MPI_Bcast(out.data(), n, MPI_CHAR, root, MPI_COMM_WORLD);
  count(0, 0, seconds_since(t0));
  return out;
#else
  (void)root;
  no_mpi();
#endif
}

void Comm::barrier() const {
  if (size_ == 1) return;
#ifdef HVI_WITH_MPI
  const auto t0 = std::chrono::steady_clock::now();
  MPI_Barrier(MPI_COMM_WORLD);
  count(0, 0, seconds_since(t0));
#endif
}

void Comm::abort(int code) const {
#ifdef HVI_WITH_MPI
  if (mpi_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

Session::Session(int& argc, char**& argv) {
#ifdef HVI_WITH_MPI
  if (!launched_by_mpirun()) return;
  int provided = 0;
  // Threads (OpenMP) run between the collectives, which only the main thread calls.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  world_.mpi_ = true;
  world_.traffic_ = std::make_shared<Traffic>();
  MPI_Comm_rank(MPI_COMM_WORLD, &world_.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &world_.size_);
#else
  (void)argc, (void)argv;
#endif
}

Session::~Session() {
#ifdef HVI_WITH_MPI
  if (world_.mpi_) MPI_Finalize();
#endif
}

bool Session::available() {
#ifdef HVI_WITH_MPI
  return true;
#else
  return false;
#endif
}

std::vector<std::size_t> split_by_weight(std::span<const double> weights, int parts) {
  if (parts < 1) throw std::invalid_argument("split_by_weight: parts must be >= 1");
  const auto p = static_cast<std::size_t>(parts);
  std::vector<std::size_t> bounds(p + 1, weights.size());
  bounds[0] = 0;
  double total = 0.0;
  for (double w : weights) total += w;
  // Range r ends where the running sum first reaches (r + 1) / parts of the total.
  double running = 0.0;
  std::size_t r = 1;
  for (std::size_t i = 0; i < weights.size() && r < p; ++i) {
    running += weights[i];
    while (r < p && running >= total * static_cast<double>(r) / static_cast<double>(p))
      bounds[r++] = i + 1;
  }
  return bounds;
}

std::vector<std::size_t> split_by_shares(std::span<const double> weights,
                                         std::span<const double> shares) {
  const std::size_t p = shares.size();
  if (p < 1) throw std::invalid_argument("split_by_shares: at least one share");
  for (double x : shares)
    if (!(x >= 0.0) || !std::isfinite(x))
      throw std::invalid_argument("split_by_shares: shares must be finite and >= 0");
  std::vector<std::size_t> bounds(p + 1, weights.size());
  bounds[0] = 0;
  double total = 0.0;
  for (double w : weights) total += w;
  // Range r - 1 ends at the first item where the running sum has reached the shares up to it,
  // of the total (a zero share: an empty range).
  double running = 0.0, upto = shares[0];
  std::size_t r = 1;
  for (std::size_t i = 0; i < weights.size() && r < p; ++i) {
    while (r < p && running >= total * upto) bounds[r] = i, upto += shares[r++];
    running += weights[i];
  }
  return bounds;
}

}  // namespace hvi::par
