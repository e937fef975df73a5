#pragma once
// The cell list of the SPH particles and ghosts, rebuilt at every rate evaluation and shared
// by everything that looks for neighbours: the moments pass and the pair pass
// (pair_kernel.hpp) and point sampling (sampling.hpp).
//
// Contract: cells are cubes of side h over the bounding box of all slots (particles, then
// ghosts), so a 2h support spans +-2 cells. Slots are sorted by cell key (x fastest), stably,
// so the order and every sum over it are deterministic. A dense grid (cells <= 8 slots +
// 65536, the usual case) stores the first slot of every cell, so that a row of cells is one
// O(1) range; a sparse one (a debris cloud spread far beyond the particle count) finds a row
// by binary search in the occupied cells. The sorted positions are kept (sx, sy, sz).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "sim/sph/ghosts.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::sph {

// The cell list as a pass looks it up: plain pointers, copied into each pass.
struct CellGrid {
  bool dense;
  const std::uint32_t* grid_first;  // dense: first slot of every cell, ncell + 1
  const std::uint64_t* cell_key;    // occupied cells, ascending
  const std::uint32_t* cell_start;  // first slot of each occupied cell, + end
  std::size_t ncells;               // occupied
  std::int64_t ncx, ncy, ncz;
  // Optional per-cell cache of the stencil rows (25 per cell, with their
  // count): filled by one pass (rows_valid false), read by the next (true),
  // so that two passes over the same cells search the rows once.
  std::pair<std::size_t, std::size_t>* row_cache = nullptr;
  std::uint8_t* row_count = nullptr;
  bool rows_valid = false;

  std::uint64_t key_of(std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
    return static_cast<std::uint64_t>((cz * ncy + cy) * ncx + cx);
  }
  // Slots of the cells cx0..cx1 of row (cy, cz): one contiguous range.
  std::pair<std::size_t, std::size_t> row(std::int64_t cx0, std::int64_t cx1, std::int64_t cy,
                                          std::int64_t cz) const {
    const auto ka = key_of(cx0, cy, cz);
    const auto kb = ka + static_cast<std::uint64_t>(cx1 - cx0);
    if (dense) return {grid_first[ka], grid_first[kb + 1]};
    const auto b = std::lower_bound(cell_key, cell_key + ncells, ka);
    const auto e = std::upper_bound(b, cell_key + ncells, kb);
    return {cell_start[b - cell_key], cell_start[e - cell_key]};
  }
};

// The box the cells cover: every slot must lie inside it.
struct CellBox {
  double x0, y0, z0, x1, y1, z1;
};

// The grid of cells of side h over a box, as CellList::build lays it: what a rank needs to
// agree with the others on which cell a point falls in (halo.hpp).
struct CellFrame {
  double bx = 0.0, by = 0.0, bz = 0.0, cs = 1.0;
  std::uint64_t ncx = 1, ncy = 1, ncz = 1;
  // false: the box exceeds 2^20 cells along an axis (a particle escaped).
  static std::optional<CellFrame> of(const CellBox& box, double h);
  // The column of a point inside the box, as CellList::build sorts it.
  std::uint64_t cell_y(double y) const {
    return std::min(static_cast<std::uint64_t>((y - by) / cs), ncy - 1);
  }
  std::uint64_t cell_z(double z) const {
    return std::min(static_cast<std::uint64_t>((z - bz) / cs), ncz - 1);
  }
};

class CellList {
 public:
  // A particle so far from the others that the grid would exceed 2^20 cells along an axis:
  // the one farthest (L1) from the origin, for the solver's diagnosis.
  struct Escaped {
    std::size_t particle;
    double distance;
  };
  // Sorts the particles and the ghosts into cells of side h.
  std::optional<Escaped> build(const Particles& particles, const Ghosts& ghosts, double h);
  // The same for the particles of `subset` alone (ascending) and the ghosts, over `box`, which
  // holds every slot of every rank: the cells are those of a build over all the ranks' slots, and
  // a cell's slots are in the same order.
  void build(const Particles& particles, const Ghosts& ghosts,
             const std::vector<std::uint32_t>& subset, const CellFrame& frame);

  CellGrid grid() const;
  std::size_t slots() const { return order_.size(); }
  std::size_t occupied_cells() const { return cell_key_.size(); }
  // Slot k (sorted): its particle or ghost index (>= particles: ghost), position, ghost flag.
  const std::vector<std::uint32_t>& order() const { return order_; }
  const std::vector<double>& x() const { return sx_; }
  const std::vector<double>& y() const { return sy_; }
  const std::vector<double>& z() const { return sz_; }
  const std::vector<std::uint8_t>& ghost() const { return sghost_; }
  // Cell coordinates of a point (not clamped) and the grid's extent in cells.
  double cell_x(double x) const { return (x - bx_) / cs_; }
  double cell_y(double y) const { return (y - by_) / cs_; }
  double cell_z(double z) const { return (z - bz_) / cs_; }
  std::int64_t cells_x() const { return static_cast<std::int64_t>(ncx_); }
  std::int64_t cells_y() const { return static_cast<std::int64_t>(ncy_); }
  std::int64_t cells_z() const { return static_cast<std::int64_t>(ncz_); }

 private:
  template <class Id>
  void sort_into_cells(const Particles& P, const Ghosts& G, std::size_t ns, Id id,
                       const CellFrame& frame);
  std::vector<std::uint64_t> keys_, tk_;
  std::vector<std::uint32_t> order_, ti_, cursor_;
  std::vector<std::uint64_t> cell_key_;
  std::vector<std::uint32_t> cell_start_;
  bool dense_ = false;
  std::vector<std::uint32_t> grid_first_;
  double bx_ = 0.0, by_ = 0.0, bz_ = 0.0, cs_ = 0.0;
  std::uint64_t ncx_ = 1, ncy_ = 1, ncz_ = 1;
  std::vector<double> sx_, sy_, sz_;
  std::vector<std::uint8_t> sghost_;
};

}  // namespace hvi::sim::sph
