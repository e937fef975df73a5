#pragma once
// Distributed SPH particles: each rank owns the particles of a tile of cells and advances only
// those, with a halo of the cells its gather reaches (docs/mpi.md, "The halo decomposition").
//
// Why: with every rank advancing every particle (the replicated data of par/comm.hpp) the
// kicks, the prediction and the constitutive update are repeated on each rank, and the rates of
// every particle go to every rank at every step. Here a rank updates its own particles only and
// receives, once a step, the state of the few it reads and does not own. A tile's halo is two
// cells thick, so the exchange shrinks with the tile's faces, not with the model; tiles cut
// along both in-plane axes (y, z) keep those faces short on many ranks, where slabs along one
// axis would get thinner than their halo.
//
// Contract (one exchange per step, after the drift):
// - The cells are those of a cell list over all the ranks' particles and ghosts (CellFrame,
//   cell_list.hpp): the box is reduced over the ranks (a minimum: exact). Rank r owns the
//   particles whose cell has y index in [y0_r, y1_r) and z index in [z0_r, z1_r): its tile of a
//   weighted recursive bisection. The ranks [a, b) of a node split into [a, m) and [m, b),
//   m = a + (b - a) / 2, by a cut across the node's longer axis (z on a tie) that gives each
//   side the share of the node's cost its ranks make up (a particle costs its rank's measured
//   time per particle; par::split_by_shares). The tiles are re-cut when the costliest passes
//   the mean by more than 5 %. Two ranks cut once across the longer axis: across z, the slabs
//   of sessions 17-19, on the bundled scenes.
// - Rank r knows, besides its own, every particle that lies, or has a mirror image (the ghosts
//   of mirrors.hpp) that lies, in its tile widened by d columns on each in-plane side: d = 2,
//   the 2h support in cells of h, or 4 with the kernel correction (its moments read the
//   neighbours of neighbours).
//   Each particle's previous owner sends it there (its state, its rates, its models' state), so
//   ownership moves with it. known() is ascending: a cell list over it sorts a cell's slots as a
//   whole build does, and every sum of the pair pass takes the operands of a one-rank run in
//   its order. The split decides who computes a value, never the value: the results are those
//   of one rank, bit for bit, on any rank count and any split.
// - Between exchanges only the owned particles are current on a rank, and the halo as the
//   exchange left it. refresh() (a collective) brings the halo up to date, for a point sample
//   by the rank whose tile holds the point (Solver::sample); synchronize() (a collective) makes
//   every particle current on every rank, for the readers of the whole state (snapshots,
//   checkpoints, the hole).
#include <array>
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
  // halo_columns: how deep the halo reaches past the tile, in cells of h: 2 for the 2h support;
  // 4 with the kernel correction, whose pair terms read the neighbours' moments, which read
  // theirs.
  Halo(const par::Comm& comm, std::size_t particles, double h, const Mirrors& mirrors, int threads,
       std::uint64_t halo_columns);

  // What a record carries: the particles' state (Particles); with the rates the next prediction
  // reads and the models' state (a step's exchange); or every rate as well (a checkpoint).
  enum class Content { particles, step, whole };

  // Every particle is current on every rank (setup, restart): the tiles split the particle
  // count evenly, without communication (every rank computes the same split).
  void assign_all(const Particles& particles);
  // After the drift of the owned particles: the frame of this step's cells, the new tiles, and
  // the exchange. busy_s: this rank's compute time in the last step (for the balance). Returns
  // nullopt, on every rank alike, when the box exceeds the cell list's limit (a particle escaped).
  std::optional<CellFrame> exchange(Particles& particles, Rates& rates, Constitutive& models,
                                    double busy_s);
  // Every rank's owned particles to every rank, with what `content` names. The halo stays as the
  // last exchange left it (the next exchange starts from the owned particles).
  void synchronize(Particles& particles, Rates& rates, Constitutive& models, Content content);
  // The owned particles' state (Content::particles) to every rank whose halo holds them, by the
  // last exchange's rule (the same frame and tiles): every known particle current again.
  void refresh(Particles& particles, Rates& rates, Constitutive& models);
  // Columns [y0, y1) x [z0, z1) of the last exchange's frame.
  struct Tile {
    std::uint64_t y0 = 0, y1 = 0, z0 = 0, z1 = 0;
    bool holds(std::uint64_t cy, std::uint64_t cz) const {
      return cy >= y0 && cy < y1 && cz >= z0 && cz < z1;
    }
    // The range along axis 0 (z) or 1 (y): [from, to).
    std::uint64_t& from(int axis) { return axis == 0 ? z0 : y0; }
    std::uint64_t& to(int axis) { return axis == 0 ? z1 : y1; }
    std::uint64_t from(int axis) const { return axis == 0 ? z0 : y0; }
    std::uint64_t to(int axis) const { return axis == 0 ? z1 : y1; }
  };
  // Whether this rank owns particle i; the rank whose tile holds the point (y, z) (the nearest
  // tile for a point outside the frame).
  bool owns(std::size_t i) const;
  std::size_t tile_of(double y, double z) const;

  // Every rank's `mine`, concatenated in rank order, on every rank (`all`, kept by the caller).
  void share(std::span<const double> mine, std::vector<double>& all);

  const std::vector<std::uint32_t>& owned() const { return owned_; }
  const std::vector<std::uint32_t>& known() const { return known_; }
  const std::vector<std::uint8_t>& known_flags() const { return known_flag_; }
  // This rank's tile, and every rank's, in the last exchange's frame.
  const Tile& own_tile() const { return tiles_[static_cast<std::size_t>(comm_.rank())]; }
  const std::vector<Tile>& tiles() const { return tiles_; }
  const CellFrame& frame() const { return frame_; }
  // Particles this rank has sent in all exchanges so far; how often the exchanges re-cut the
  // tiles (the imbalance bound passed).
  std::size_t sent_total() const { return sent_total_; }
  std::size_t recuts() const { return recuts_; }
  // Rank r's tile in metres, {y0, y1, z0, z1}, in the last exchange's frame.
  std::array<double, 4> tile_m(std::size_t r) const;

 private:
  // The y (along_y) or z columns of coordinate u and of its mirror images across `axis`
  // (identity first); returns the count.
  int columns(const MirrorAxis& axis, double u, bool along_y, std::uint64_t* out) const;
  // Calls to(r) for every other rank r whose tile or halo holds owned particle i or an image of
  // it; returns whether this rank's does.
  template <class F>
  bool for_readers(const Particles& P, std::size_t i, F&& to) const;
  // The bisection's nodes (breadth first; node 0 holds every rank, a leaf one). A node's cut
  // is kept as a coordinate, so that the next frames (their origin moves with the box) can
  // place it again.
  struct Node {
    std::size_t first_rank = 0, ranks = 1, depth = 0, lower = 0, upper = 0;  // children
    int axis = 0;  // 0: the cut is across z, 1: across y
    double at = 0.0;
    std::uint64_t cut = 0;  // the column of `at` in this frame
    Tile box;
  };
  // Cuts every node anew: fill(level, offsets, histogram) adds each particle's weight to
  // histogram[offsets[k] + column - lower bound] of the node level[k] whose box holds it
  // (columns along that node's axis), summed over the ranks where the particles are spread.
  template <class Fill>
  void bisect(Fill&& fill);
  // The node whose box holds column (cy, cz), descending no deeper than `depth`; the boxes of
  // a node's children from its cut column; the leaves' boxes as the ranks' tiles.
  std::size_t node_of(std::uint64_t cy, std::uint64_t cz, std::size_t depth) const;
  std::size_t rank_of(std::uint64_t cy, std::uint64_t cz) const {
    return nodes_[node_of(cy, cz, depth_)].first_rank;
  }
  // The frame's first coordinate along axis 0 (z) or 1 (y).
  double origin(int axis) const { return axis == 0 ? frame_.bz : frame_.by; }
  void pass_box_down(const Node& n);
  void lay_tiles();
  // The last cuts placed in this step's frame; kept unless the costliest rank's cost passes
  // the mean by more than kImbalanceBound (after the tally). Returns whether there were cuts.
  bool place_kept_cuts();
  bool within_bound(const std::vector<double>& cost) const;
  // Adds `weight` for each particle of `list` to the histogram of the node of `level` that
  // holds it (bisect's layout).
  void add_to_histograms(const Particles& P, const std::vector<std::uint32_t>& list, double weight,
                         const std::vector<std::size_t>& level,
                         const std::vector<std::size_t>& offsets,
                         std::vector<double>& histogram) const;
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
  std::vector<Node> nodes_;
  std::size_t depth_ = 0;    // of the deepest leaf
  bool cut_ = false;         // whether nodes_ hold cuts to keep
  std::vector<Tile> tiles_;  // rank -> tile
  std::vector<double> busy_s_, owned_count_;
  bool timed_ = false;
  std::vector<std::uint32_t> owned_, known_;
  std::vector<std::uint8_t> known_flag_;
  // Buffers kept from step to step: a fresh one of megabytes costs its page faults every time.
  std::vector<std::vector<std::uint32_t>> send_;  // the particles for each rank
  std::vector<double> out_, in_;
  std::vector<std::size_t> out_counts_, in_counts_;
  std::size_t sent_total_ = 0, recuts_ = 0;
};

// The message of a failure the ranks agreed on (the lowest-numbered failing particle, found by
// a reduction), from the one rank that owns that particle (mine_is_first; `mine` is its
// message there and ignored elsewhere), on every rank.
std::string agreed_message(const par::Comm& comm, bool mine_is_first, const std::string& mine);

}  // namespace hvi::sim::sph
