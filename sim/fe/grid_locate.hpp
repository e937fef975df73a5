#pragma once
// Locating a point in the FE grid (sim/fe/grid.hpp): which element holds
// it and where in that element.
//
// Why one place: the force point, the gauges (fe::Solver), the probes (the
// driver, sim/simulate.cpp) and the tie's bonds (sim/tie/coupled.cpp) all need
// the same answer, with the same tolerance at the plate's edge and the same
// clamping; written out per caller the copies drift apart.
//
// Maths contract, per axis (x, y, z alike) with origin v0, spacing h, n elements:
// - Grid coordinate u = (v - v0) / h: element e spans u in [e, e + 1].
// - On the grid when -kOnGridTol <= u <= n + kOnGridTol (kOnGridTol = 1e-9 of an
//   element): a point on the plate's edge, or a rounding error beyond it, is on
//   the plate. Further out is off the grid (NaN counts as on it, as it always has).
// - Element index e = clamp(floor(u), 0, n - 1): a point on an element boundary
//   belongs to the element on its + side, except on the last boundary u = n,
//   which belongs to element n - 1; points within the tolerance outside are
//   clamped to the first or last element.
// - Local coordinate s = clamp(u - e, 0, 1), in [0, 1] (0 at the element's low
//   node, 1 at its high node; the bilinear/trilinear weights are s and 1 - s).
//   A point may be given its local coordinate in an element other than its own
//   (local_coordinate(u, e) with any e): it is clamped to that element.
// The cut-out (Grid::in_hole) is the caller's concern: the callers differ in
// what a point in it means.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "sim/fe/grid.hpp"

namespace hvi::sim::fe {

inline constexpr double kOnGridTol = 1e-9;  // of an element

// u = (v - v0) / h.
inline double grid_coordinate(double v, double v0, double h) {
  return (v - v0) / h;
}

// -tol <= u <= n + tol (true for NaN).
inline bool on_grid(double u, int n, double tol = kOnGridTol) {
  return !(u < -tol || u > n + tol);
}

// clamp(floor(u), 0, n - 1).
inline int element_index(double u, int n) {
  return std::clamp(static_cast<int>(std::floor(u)), 0, n - 1);
}

// clamp(u - e, 0, 1): the local coordinate in [0, 1] of u in element e.
inline double local_coordinate(double u, int e) {
  return std::clamp(u - e, 0.0, 1.0);
}

// One axis.
struct AxisCell {
  int index = 0;
  double local = 0.0;
};

// The element holding grid coordinate u of an axis of n elements; nullopt off the grid.
inline std::optional<AxisCell> locate_on_axis(double u, int n, double tol = kOnGridTol) {
  if (!on_grid(u, n, tol)) return std::nullopt;
  AxisCell c;
  c.index = element_index(u, n);
  c.local = local_coordinate(u, c.index);
  return c;
}

// An element (i, j, k) and a point's local coordinates in it, each in [0, 1].
struct GridCell {
  int i = 0, j = 0, k = 0;
  double xi = 0.0, eta = 0.0, zeta = 0.0;
};

// The grid coordinates of (x, y, z).
inline std::array<double, 3> grid_coordinates(const Grid& g, double x, double y, double z) {
  return {grid_coordinate(x, g.x0, g.hx), grid_coordinate(y, g.y0, g.hy),
          grid_coordinate(z, g.z0, g.hz)};
}

// The element holding (x, y, z) (the cut-out not considered); nullopt when it is
// off the grid along any axis.
inline std::optional<GridCell> locate_in_grid(const Grid& g, double x, double y, double z) {
  const auto u = grid_coordinates(g, x, y, z);
  const auto cx = locate_on_axis(u[0], g.nx);
  if (!cx) return std::nullopt;
  const auto cy = locate_on_axis(u[1], g.ny);
  if (!cy) return std::nullopt;
  const auto cz = locate_on_axis(u[2], g.nz);
  if (!cz) return std::nullopt;
  return GridCell{cx->index, cy->index, cz->index, cx->local, cy->local, cz->local};
}

// The local coordinates of (x, y, z) in element (c.i, c.j, c.k), clamped to it.
inline void set_local_coordinates(const Grid& g, double x, double y, double z, GridCell& c) {
  const auto u = grid_coordinates(g, x, y, z);
  c.xi = local_coordinate(u[0], c.i);
  c.eta = local_coordinate(u[1], c.j);
  c.zeta = local_coordinate(u[2], c.k);
}

}  // namespace hvi::sim::fe
