#pragma once
// Symmetry planes of the SPH model (solver.hpp, "Symmetry"): a mirror plane at y = impact.y
// (z = impact.z) for physics.symmetry_y (_z), and for lateral_periodic the side faces of the
// target column. They act twice per step: as a ghost source (the images within reach 2h of a
// plane, ghosts.hpp), and after the drift, reflecting a particle that crossed a plane back in
// (position mirrored, normal velocity reversed).
//
// Images of a coordinate u along one axis: a mirror u' = 2 lo - u (or 2 hi - u), and with two
// planes (a column of width w) the periodic sequence of mirrors and translations by 2 w.
#include <cstdint>
#include <vector>

#include "sim/sph/ghosts.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::sph {

struct MirrorAxis {
  bool lo_on = false, hi_on = false;
  double lo = 0.0, hi = 0.0;
  bool any() const { return lo_on || hi_on; }
};

struct AxisImage {
  double sign;    // +1 translation, -1 mirror
  double offset;  // u' = sign * u + offset
};

// The images of u within reach of the modelled interval, identity first; at most 16.
int axis_images(const MirrorAxis& a, double u, double reach, AxisImage* out);

struct Mirrors {
  MirrorAxis y, z;

  bool any() const { return y.any() || z.any(); }
  // Appends every image (other than the particle itself) within `reach` of the model.
  void add_ghosts(const Particles& particles, double reach, Ghosts& ghosts) const;
  // The same for the particles of `subset` (ascending) alone: their ghosts in the order that
  // the whole set's would have.
  void add_ghosts(const Particles& particles, double reach, Ghosts& ghosts,
                  const std::vector<std::uint32_t>& subset) const;
  // Reflects particle i back inside if it crossed a plane.
  void keep_inside(Particles& particles, std::size_t i) const;
};

}  // namespace hvi::sim::sph
