#pragma once
// What the SPH near field accepts of a scene, stated once (issue 12): the scene's
// validation (sim/scene_validate.cpp) refuses a deck, or a Scene built in code,
// outside these ranges with a message naming the key, and the SPH solver
// (sim/sph/) reads the same bounds. It lives with the scene, the layer below the
// solvers (docs/sim-architecture.md).
#include <string>

namespace hvi::sim::sph {

struct Range {
  double lo, hi;
  bool hi_open;      // [lo, hi) rather than [lo, hi]
  const char* text;  // "[lo, hi]" as a message shows it
  constexpr bool contains(double v) const { return v >= lo && (hi_open ? v < hi : v <= hi); }
  std::string str() const { return text; }
};

// resolution.smoothing_ratio, h / dx. The scene's [1, 2], not the solver's
// former [1, 3]: it is the stricter of the two, the range docs/simulate.md
// states, and the only one a deck could reach (the loader refused more). At
// h = 2 dx the support 2h already holds ~270 neighbours per particle; beyond,
// the pair pass grows as h^3 and a shock is smeared over more than 8 spacings,
// which no study here has validated.
inline constexpr Range kSmoothingRatio{1.0, 2.0, false, "[1, 2]"};

// projectile.angle_deg, from the plate normal. [0, 88), not the scene's former
// [0, 89]: the solver already said "must be below 88 degrees (grazing
// beyond)", though its test (cos a < 0.02) let angles up to 88.85 through, and
// a deck at 88-89 degrees passed the loader only to be refused (or not) by the
// solver without the deck's file and line. Beyond 88 degrees the normal speed
// is under 3.5 % of the impact speed: a grazing contact the lattice does not
// resolve.
inline constexpr Range kAngleDeg{0.0, 88.0, true, "[0, 88)"};

}  // namespace hvi::sim::sph
