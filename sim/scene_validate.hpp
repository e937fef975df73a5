#pragma once
// What a Scene must satisfy before a solver is built from it, stated once per
// options struct (issue 12), in the manner of Ceres' Options::IsValid: each
// validate() returns the first problem it finds, naming the key (the deck's
// dotted name) and what was expected, or nothing when the part is valid.
//
// Why here and not in the loader: a Scene built in C++ (tests, studies, the
// Python module) must be refused for the same reasons and in the same words
// as a deck. The deck loader (sim/scene.cpp) fills in the defaults a deck
// leaves unsaid, then calls Scene::validate() and prefixes the problem with
// the file:line (or `--set key`) that set the key: "file:line: key: what".
//
// Contract: the validators read a resolved Scene (defaults applied, as
// load_scene returns it); they do not change it and do not load files. Parts
// that do not run are not checked (a scene without SPH has no projectile).
// What only a deck can get wrong (an unknown key, a type, a material name, a
// key given where it means nothing) stays with the loader.
#include <optional>

#include "sim/scene.hpp"

namespace hvi::sim {

using Validation = std::optional<SceneProblem>;

// Thickness in (0, 0.1] m (a thin plate), sizes > 0.
Validation validate(const TargetSpec& target);
// On the plate: |y| <= size_y / 2, |z| <= size_z / 2.
Validation validate(const ImpactSpec& impact, const TargetSpec& target);
// Speed in (0, 20000] m/s, angle in sph::kAngleDeg, diameter > 0, a slab's
// thickness > 0.
Validation validate(const ProjectileSpec& projectile);
// The particle spacing and smoothing ratio (SPH runs), the SPH region
// (inside the plate around the impact point, at least 2 spacings), the
// element size and layers (FE runs).
Validation validate(const ResolutionSpec& resolution, const Scene& scene);
// Which fields run and how they combine (lateral periodicity, mirror planes
// that really are mirror planes of the problem), the SPH parameters.
Validation validate(const PhysicsSpec& physics, const Scene& scene);
// End time > 0, CFL in (0, 1], gauge rate in (0, 1e9] Hz giving 2 to 1e7
// samples, snapshot interval >= 0.
Validation validate(const TimeSpec& time);
// Only an enabled pulse: peak in (0, 1e6] N, 0 <= rise < duration < end time.
Validation validate(const ForcePulseSpec& force, const TimeSpec& time);
// Unique ids across sensors and probes, every gauge on (in) the plate,
// no two sensors at one point.
Validation validate_gauges(const Scene& scene);

}  // namespace hvi::sim
