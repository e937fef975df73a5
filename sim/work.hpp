#pragma once
// Why: a scene's cost grows as the inverse fourth power of its spacing (three
// for the particles, one for the time step), so a slip of the keyboard
// (sph_spacing_m = 1e-7) asks for 1e14 particle-steps and hangs the machine.
// The commands estimate the work from the scene alone, before allocating, and
// refuse with the estimate what passes a stated bound unless --force is given.
//
// Contract: estimate_work(scene) counts the SPH particles (target region plus
// projectile, no symmetry credit) and the FE elements (the whole plate), and
// takes the steps as end_s over the smaller of the SPH step (Eq. 14: cfl h /
// (cL + v), cL the fastest longitudinal speed of the materials, v the impact
// speed) and the FE step (0.9 of 2 / omega_max of a brick, ~ dx_min / (cL
// sqrt(3))). With time.fe_subcycling the FE steps at time.fe_step_fraction of
// its step and the SPH at the smaller of its own and that (docs/tie.md), so each
// solver has its own count. Within a factor of ~2 of what a run takes: the bounds
// are orders of magnitude apart from any scene worth running.
#include <string>

#include "sim/scene.hpp"

namespace hvi::sim {

struct WorkEstimate {
  double particles = 0.0;
  double elements = 0.0;
  double steps = 0.0;      // the driver's (summary.json `steps`)
  double sph_steps = 0.0;  // = steps unless the FE sub-cycles
  double fe_steps = 0.0;
  double particle_steps() const { return particles * sph_steps; }
  double element_steps() const { return elements * fe_steps; }
};

// Bounds sized for a day of one 2-core machine (the default scene, measured on
// an AMD EPYC: 3.3e5 particle-steps/s and 5.9e6 element-steps/s) and for memory
// (~1 kB a particle with its neighbours, ~0.5 kB an element).
struct WorkBounds {
  double particles = 2e7;
  double elements = 2e7;
  double particle_steps = 3e10;
  double element_steps = 5e11;
};

// "2e+07 particles or elements, ..." for help texts and messages.
std::string describe(const WorkBounds& bounds);

WorkEstimate estimate_work(const Scene& scene);

// Throws InputError naming the scene file and the key that drives the excess
// (spacing, element size, projectile size), with the estimate and the bound.
void check_work(const Scene& scene, const std::string& scene_file, const WorkBounds& bounds = {});

}  // namespace hvi::sim
