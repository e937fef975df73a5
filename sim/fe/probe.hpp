#pragma once
// Reading the FE plate at a point: displacement, velocity, strain and stress
// from the trilinear interpolation of the element holding it, the FE's
// counterpart of sph::Solver::sample (sim/sph/solver.hpp PointSample).
//
// Why here: the strain and stress of the far field are the FE's to compute
// (its material constants, its shape functions); a caller that wants a value
// at a point asks, and is told whether the FE covers it (valid) rather than
// catching an error.
//
// Contract (model coordinates: no mirroring at symmetry planes, which is the
// caller's mapping).
// - The cells: the elements holding (x +- d, y +- d, z +- d), d a millionth of
//   the smallest element size, outside the cut-out, each once (grid_locate.hpp
//   for "holding"). Inside an element that is the element itself; on a face,
//   edge or node (the mid-plane x = 0 is a node plane with an even number of
//   layers) the elements meeting there, so the reading is the mean over them,
//   not the + side's. The point's local coordinates in each cell are its own,
//   clamped to the cell.
// - valid = false, every value 0, when there is no cell (off the grid, or all
//   cells in the cut-out). No exception.
// - Per cell the trilinear shape functions N_n and their gradients; the
//   reading is the equal-weight mean over the cells of u, v = sum N_n v_n and
//   grad u = sum u_n (grad N_n)^T. v is the leapfrog velocity v_{n+1/2} of the
//   last step (Solver::velocities), u the displacement at time().
// - strain = sym(grad u) (tensor shear components), stress = 2 mu eps +
//   lambda tr(eps) I with the solver's Lame constants (tension positive),
//   p = -tr(stress) / 3, rho = rho0 / (1 + tr(eps)).
// - Component order of strain and stress: xx, yy, zz, xy, xz, yz.
#include <array>
#include <vector>

#include "sim/fe/grid.hpp"
#include "sim/fe/grid_locate.hpp"

namespace hvi::sim::fe {

struct PointSample {
  bool valid = false;
  std::array<double, 3> displacement{}, velocity{};
  std::array<double, 9> displacement_gradient{};  // du_a/dx_b at [3a + b]
  std::array<double, 6> strain{};                 // xx, yy, zz, xy, xz, yz
  std::array<double, 6> stress{};                 // xx, yy, zz, xy, xz, yz
  double p = 0.0, rho = 0.0;
};

// The cells a point is read from (empty: not covered).
struct ProbeHandle {
  std::vector<GridCell> cells;
  bool covered() const { return !cells.empty(); }
};

ProbeHandle find_probe_cells(const Grid& g, double x, double y, double z);

// The elastic constants a probe turns strain into stress and density with.
struct ProbeMaterial {
  double lambda = 0.0, mu = 0.0, rho0 = 0.0;
};

// u[d], v[d]: the node fields of component d (indexed by Grid::node).
PointSample probe_cells(const Grid& g, const ProbeMaterial& material, const double* const* u,
                        const double* const* v, const ProbeHandle& h);

}  // namespace hvi::sim::fe
