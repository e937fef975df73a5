#pragma once
// The initial SPH state of a scene (solver.hpp, "Geometry"): particles on a cubic lattice of
// spacing dx filling the target's SPH region and the projectile, the symmetry planes the scene
// names (mirrors.hpp), the target particles the FE far field drives (within 2h of the
// region's lateral boundary when physics.far_field = fe), and the discretised faces.
//
// Contract: projectile particles first, then target; each particle at rest (target) or at the
// impact velocity (projectile), at the reference density and temperature, zero energy, stress
// and damage, mass rho0 dx^3, h = smoothing ratio dx. Throws InputError naming the key when
// nothing fits (no projectile particle, an empty SPH region, a grazing angle).
#include <cstddef>
#include <vector>

#include "sim/scene.hpp"
#include "sim/sph/mirrors.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::sph {

struct InitialState {
  Particles particles;
  Mirrors mirrors;
  std::vector<std::size_t> driven;  // ascending
  double front_x = 0.0, back_x = 0.0;
};

InitialState build_initial_state(const Scene& scene, double dx, double h, double gap_spacings);

}  // namespace hvi::sim::sph
