#pragma once
// Point sampling of the SPH field (Solver::sample, PointSample in solver.hpp): the kernel
// interpolation at any point from the particles and ghosts in reach 2h, looked up in the
// cell list of the last rate evaluation (cell_list.hpp), so a sample costs one stencil of
// cells. Shepard-normalised values; the displacement gradient from a first-order-corrected
// kernel gradient (exact for a linear field). Not valid where the kernel sum of particle
// volumes is below 0.3 (outside the body, in a void) or outside the grid.
#include "sim/sph/cell_list.hpp"
#include "sim/sph/ghosts.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::sph {

PointSample sample_at(const Particles& particles, const Ghosts& ghosts, const CellList& cells,
                      double h, double x, double y, double z);

}  // namespace hvi::sim::sph
