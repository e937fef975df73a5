#pragma once
// Distributed SPH particles: each rank owns the particles of a slab of cells and advances only
// those, with a halo of the cells its gather reaches (docs/mpi.md, "The halo decomposition").
//
// Why: with every rank advancing every particle (the replicated data of par/comm.hpp) the
// kicks, the prediction and the constitutive update are repeated on each rank, and the rates of
// every particle go to every rank at every step. Here a rank updates its own particles only and
// receives, once a step, the state of the few it reads and does not own. A slab's halo is two
// cells thick, so the exchange shrinks with the slab's face, not with the model.
//
// Contract (one exchange per step, after the drift):
// - The cells are those of a cell list over all the ranks' particles and ghosts (CellFrame,
//   cell_list.hpp): the box is reduced over the ranks (a minimum: exact). Rank r owns the
//   particles whose cell has z index in [lo_r, hi_r): the occupied z columns split by their
//   cost (particles times each rank's measured time per particle; par::split_by_shares),
//   re-cut when the costliest slab passes the mean by more than 5 %.
// - Rank r knows, besides its own, every particle that lies, or has a mirror image (the ghosts
//   of mirrors.hpp) that lies, in columns [lo_r - d, hi_r + d): d = 2, the 2h support in cells
//   of h, or 4 with the kernel correction (its moments read the neighbours of neighbours).
//   Each particle's previous owner sends it there (its state, its rates, its models' state), so
//   ownership moves with it. known() is ascending: a cell list over it sorts a cell's slots as a
//   whole build does, and every sum of the pair pass takes the operands of a one-rank run in
//   its order. The split decides who computes a value, never the value: the results are those
//   of one rank, bit for bit, on any rank count and any split.
// - Between exchanges only the owned particles are current on a rank, and the halo as the
//   exchange left it. refresh() (a collective) brings the halo up to date, for a point sample
//   by the rank whose slab holds the point (Solver::sample); synchronize() (a collective) makes
//   every particle current on every rank, for the readers of the whole state (snapshots,
//   checkpoints, the hole).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "par/comm.hpp"
#include "sim/sph/cell_list.hpp"
#include "sim/sph/constitutive.hpp"
#include "sim/sph/fields.hpp"
#include "sim/sph/mirrors.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::sph {

class Halo {
 public:
  // halo_columns: how deep the halo reaches past the slab, in cells of h: 2 for the 2h support;
  // 4 with the kernel correction, whose pair terms read the neighbours' moments, which read
  // theirs.
  Halo(const par::Comm& comm, std::size_t particles, double h, const Mirrors& mirrors, int threads,
       std::uint64_t halo_columns);

  // What a record carries: the particles' state (Particles); with the rates the next prediction
  // reads and the models' state (a step's exchange); or every rate as well (a checkpoint).
  enum class Content { particles, step, whole };

  // Every particle is current on every rank (setup, restart): the slabs split the particle
  // count evenly, without communication (every rank computes the same split).
  void assign_all(const Particles& particles);
  // After the drift of the owned particles: the frame of this step's cells, the new slabs, and
  // the exchange. busy_s: this rank's compute time in the last step (for the balance). Returns
  // nullopt, on every rank alike, when the box exceeds the cell list's limit (a particle escaped).
  std::optional<CellFrame> exchange(Particles& particles, Rates& rates, Constitutive& models,
                                    double busy_s);
  // Every rank's owned particles to every rank, with what `content` names. The halo stays as the
  // last exchange left it (the next exchange starts from the owned particles).
  void synchronize(Particles& particles, Rates& rates, Constitutive& models, Content content);
  // The owned particles' state (Content::particles) to every rank whose halo holds them, by the
  // last exchange's rule (the same frame and slabs): every known particle current again.
  void refresh(Particles& particles, Rates& rates, Constitutive& models);
  // Whether this rank owns particle i; the rank whose slab holds the height z (the nearest slab
  // for a z outside the frame).
  bool owns(std::size_t i) const;
  std::size_t slab_of(double z) const;

  // Every rank's `mine`, concatenated in rank order, on every rank (`all`, kept by the caller).
  void share(std::span<const double> mine, std::vector<double>& all);

  const std::vector<std::uint32_t>& owned() const { return owned_; }
  const std::vector<std::uint32_t>& known() const { return known_; }
  const std::vector<std::uint8_t>& known_flags() const { return known_flag_; }
  // The cell keys of this rank's slab in the last exchange's frame: [first, second).
  std::pair<std::uint64_t, std::uint64_t> own_keys() const;
  const CellFrame& frame() const { return frame_; }
  // Particles this rank has sent in all exchanges so far.
  std::size_t sent_total() const { return sent_total_; }

 private:
  // The z columns of particle i and of its mirror images (identity first); returns the count.
  int columns(const Particles& P, std::size_t i, std::uint64_t* out) const;
  // Calls to(r) for every other rank r whose slab or halo holds owned particle i or an image of
  // it; returns whether this rank's does.
  template <class F>
  bool for_readers(const Particles& P, std::size_t i, F&& to) const;
  void split(const std::vector<double>& cost);
  // Keeps the last slabs (in this step's frame) unless the costliest rank's share of `cost`
  // passes the mean by more than kImbalanceBound; returns whether it kept them.
  bool keep_slabs(const std::vector<double>& cost);
  // The records (rec: the Record of halo.cpp) of the particles send_[r] to rank r, for every r;
  // what the others sent this rank lands in in_ and is unpacked.
  template <class R>
  void send_records(const R& rec, Constitutive& models);

  par::Comm comm_;
  double reach_ = 0.0;  // 2h: the ghosts' reach
  Mirrors mirrors_;
  int threads_ = 1;
  std::uint64_t halo_columns_ = 2;
  CellFrame frame_;
  std::vector<std::size_t> bounds_;  // z column bounds of the ranks' slabs, size() + 1
  std::vector<double> slab_z_;       // the slabs' lower bounds in z (m), for the next balance
  std::vector<double> busy_s_, owned_count_;
  bool timed_ = false;
  std::vector<std::uint32_t> owned_, known_;
  std::vector<std::uint8_t> known_flag_;
  // Buffers kept from step to step: a fresh one of megabytes costs its page faults every time.
  std::vector<std::vector<std::uint32_t>> send_;  // the particles for each rank
  std::vector<double> out_, in_;
  std::vector<std::size_t> out_counts_, in_counts_;
  std::size_t sent_total_ = 0;
};

// The message of a failure the ranks agreed on (the lowest-numbered failing particle, found by
// a reduction), from the one rank that owns that particle (mine_is_first; `mine` is its
// message there and ignored elsewhere), on every rank.
std::string agreed_message(const par::Comm& comm, bool mine_is_first, const std::string& mine);

}  // namespace hvi::sim::sph
