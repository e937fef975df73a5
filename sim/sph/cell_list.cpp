// Cell list of the SPH particles and ghosts (cell_list.hpp).
#include "sim/sph/cell_list.hpp"

#include <bit>
#include <cmath>

namespace hvi::sim::sph {
namespace {

// LSD radix sort of (key, id) pairs by the low `bits` bits of the key; stable.
void radix_sort(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& ids, int bits,
                std::vector<std::uint64_t>& tk, std::vector<std::uint32_t>& ti) {
  constexpr int R = 11;
  constexpr std::size_t B = std::size_t{1} << R;
  const std::size_t n = keys.size();
  tk.resize(n);
  ti.resize(n);
  std::vector<std::size_t> count(B);
  for (int shift = 0; shift < bits; shift += R) {
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t i = 0; i < n; ++i) ++count[(keys[i] >> shift) & (B - 1)];
    std::size_t sum = 0;
    for (auto& c : count) {
      const std::size_t t = c;
      c = sum;
      sum += t;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t d = count[(keys[i] >> shift) & (B - 1)]++;
      tk[d] = keys[i];
      ti[d] = ids[i];
    }
    keys.swap(tk);
    ids.swap(ti);
  }
}

}  // namespace

CellGrid CellList::grid() const {
  CellGrid g{};
  g.dense = dense_;
  g.grid_first = grid_first_.data();
  g.cell_key = cell_key_.data();
  g.cell_start = cell_start_.data();
  g.ncells = cell_key_.size();
  g.ncx = static_cast<std::int64_t>(ncx_);
  g.ncy = static_cast<std::int64_t>(ncy_);
  g.ncz = static_cast<std::int64_t>(ncz_);
  return g;
}

std::optional<CellFrame> CellFrame::of(const CellBox& b, double h) {
  CellFrame f;
  f.cs = h;  // cell = h: the 2h support spans +-2 cells
  f.bx = b.x0, f.by = b.y0, f.bz = b.z0;
  const double lim = 1u << 20;
  const double ex = (b.x1 - b.x0) / f.cs, ey = (b.y1 - b.y0) / f.cs, ez = (b.z1 - b.z0) / f.cs;
  if (!(ex < lim && ey < lim && ez < lim)) return std::nullopt;
  f.ncx = static_cast<std::uint64_t>(ex) + 1;
  f.ncy = static_cast<std::uint64_t>(ey) + 1;
  f.ncz = static_cast<std::uint64_t>(ez) + 1;
  return f;
}

std::optional<CellList::Escaped> CellList::build(const Particles& P, const Ghosts& G, double h) {
  const std::size_t n = P.size(), ns = n + G.size();
  auto X = [&](std::size_t s) { return s < n ? P.x[s] : G.x[s - n]; };
  auto Y = [&](std::size_t s) { return s < n ? P.y[s] : G.y[s - n]; };
  auto Z = [&](std::size_t s) { return s < n ? P.z[s] : G.z[s - n]; };
  CellBox box{X(0), Y(0), Z(0), X(0), Y(0), Z(0)};
  for (std::size_t s = 1; s < ns; ++s) {
    box.x0 = std::min(box.x0, X(s)), box.x1 = std::max(box.x1, X(s));
    box.y0 = std::min(box.y0, Y(s)), box.y1 = std::max(box.y1, Y(s));
    box.z0 = std::min(box.z0, Z(s)), box.z1 = std::max(box.z1, Z(s));
  }
  const auto frame = CellFrame::of(box, h);
  if (!frame) {
    Escaped worst{0, -1.0};
    for (std::size_t i = 0; i < n; ++i) {
      const double d = std::abs(P.x[i]) + std::abs(P.y[i]) + std::abs(P.z[i]);
      if (!(d <= worst.distance)) worst = {i, d};
    }
    return worst;
  }
  sort_into_cells(
      P, G, ns, [](std::size_t s) { return s; }, *frame);
  return std::nullopt;
}

void CellList::build(const Particles& P, const Ghosts& G, const std::vector<std::uint32_t>& subset,
                     const CellFrame& frame) {
  const std::size_t m = subset.size(), n = P.size();
  // Slot s: the subset's particles, then the ghosts; its id as a whole build numbers it.
  auto id = [&](std::size_t s) { return s < m ? std::size_t{subset[s]} : n + (s - m); };
  sort_into_cells(P, G, m + G.size(), id, frame);
}

template <class Id>
void CellList::sort_into_cells(const Particles& P, const Ghosts& G, std::size_t ns, Id id,
                               const CellFrame& f) {
  const std::size_t n = P.size();
  auto X = [&](std::size_t s) { return s < n ? P.x[s] : G.x[s - n]; };
  auto Y = [&](std::size_t s) { return s < n ? P.y[s] : G.y[s - n]; };
  auto Z = [&](std::size_t s) { return s < n ? P.z[s] : G.z[s - n]; };
  cs_ = f.cs;
  bx_ = f.bx, by_ = f.by, bz_ = f.bz;
  ncx_ = f.ncx, ncy_ = f.ncy, ncz_ = f.ncz;
  keys_.resize(ns);
  order_.resize(ns);
  const CellGrid g = grid();
  for (std::size_t k = 0; k < ns; ++k) {
    const std::size_t s = id(k);
    const auto cx = static_cast<std::uint64_t>((X(s) - bx_) / cs_);
    const auto cy = static_cast<std::uint64_t>((Y(s) - by_) / cs_);
    const auto cz = static_cast<std::uint64_t>((Z(s) - bz_) / cs_);
    keys_[k] = g.key_of(static_cast<std::int64_t>(std::min(cx, ncx_ - 1)),
                        static_cast<std::int64_t>(std::min(cy, ncy_ - 1)),
                        static_cast<std::int64_t>(std::min(cz, ncz_ - 1)));
    order_[k] = static_cast<std::uint32_t>(s);
  }
  const std::uint64_t ncell = ncx_ * ncy_ * ncz_;
  dense_ = ncell <= 8 * static_cast<std::uint64_t>(ns) + 65536;
  if (dense_) {
    // Counting sort, O(N + cells); stable, so the order is deterministic.
    grid_first_.assign(ncell + 1, 0);
    for (std::size_t s = 0; s < ns; ++s) ++grid_first_[keys_[s] + 1];
    for (std::uint64_t c = 0; c < ncell; ++c) grid_first_[c + 1] += grid_first_[c];
    tk_.resize(ns);
    ti_.resize(ns);
    cursor_.assign(grid_first_.begin(), grid_first_.end() - 1);
    for (std::size_t s = 0; s < ns; ++s) {
      const std::uint32_t d = cursor_[keys_[s]]++;
      tk_[d] = keys_[s];
      ti_[d] = order_[s];
    }
    keys_.swap(tk_);
    order_.swap(ti_);
  } else {
    const int bits = static_cast<int>(std::bit_width(ncell));
    radix_sort(keys_, order_, bits, tk_, ti_);
  }
  cell_key_.clear();
  cell_start_.clear();
  for (std::size_t k = 0; k < ns; ++k)
    if (k == 0 || keys_[k] != keys_[k - 1]) {
      cell_key_.push_back(keys_[k]);
      cell_start_.push_back(static_cast<std::uint32_t>(k));
    }
  cell_start_.push_back(static_cast<std::uint32_t>(ns));
  sx_.resize(ns);
  sy_.resize(ns);
  sz_.resize(ns);
  sghost_.resize(ns);
  for (std::size_t k = 0; k < ns; ++k) {
    const std::size_t s = order_[k];
    sx_[k] = X(s);
    sy_[k] = Y(s);
    sz_[k] = Z(s);
    sghost_[k] = s >= n;
  }
}

}  // namespace hvi::sim::sph
