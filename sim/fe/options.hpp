#pragma once
// The FE far field's knobs that are not part of the scene: the integration
// rule, the time-step safety, the absorbing layer's shape, the cut-out for the
// SPH tie, a force history replacing the scene's pulse, threads.
//
// Why apart from sim::Scene: they are numerical choices of this solver (tests
// and studies vary them; the driver sets threads and the tie inset), not a
// description of the experiment.
#include <array>
#include <cmath>
#include <functional>
#include <limits>

#include "par/comm.hpp"
#include "sim/fe/element.hpp"

namespace hvi::sim::fe {

struct Options {
  Integration integration = Integration::incompatible_modes;
  double hourglass_coefficient = 0.05;  // one_point only
  double safety = 0.9;                  // fraction of the element's critical step 2/omega_max
  double absorbing_width_m = 0.0;       // 0: 20% of the smaller damped in-plane extent
  double absorbing_strength = 4.0;      // A in c_max = 3 A cL / w
  // Verification: both y faces are symmetry planes (a strip carrying
  // straight-crested, plane-strain waves, as in Rayleigh-Lamb theory).
  bool strip_y = false;
  // Cut the SPH region out of the grid when the scene has an SPH near field.
  bool hole = true;
  // Shrink the cut-out by this much on each side (the tie: the SPH particles
  // driven by the FE, within 2h of the region's boundary, must lie inside FE
  // elements). A hole edge on a symmetry plane stays on the plane.
  double hole_inset_m = 0.0;
  // The tie's cut-out edge by edge (y low, y high, z low, z high; model coordinates), which
  // replaces hole_inset_m where set: the edge goes to the last element boundary before `at`
  // (seen from outside the region), or, where that would leave `keep` in the hole, to the
  // first one at or past `keep` (tie::hole_edges: `at` between the driven and the free particles'
  // volumes, `keep` the driven particle nearest the SPH region's centre). The band the edge
  // leaves uncovered before `at` gives its mass to the edge's nodes.
  struct HoleEdge {
    double at = std::numeric_limits<double>::quiet_NaN();
    double keep = std::numeric_limits<double>::quiet_NaN();
    bool set() const { return std::isfinite(at) && std::isfinite(keep); }
  };
  std::array<HoleEdge, 4> hole_edges{};
  // Replaces the pulse of scene.force (force in N as a function of time) when set;
  // the point and direction stay those of the scene.
  std::function<double(double)> force_history;
  int threads = 0;  // 0: OpenMP default from 50,000 elements, 1 below
  // The ranks that share the element forces (par/comm.hpp): each computes a slab of element
  // columns (j); every rank holds and updates every node, bit for bit as one rank would.
  par::Comm comm;
};

}  // namespace hvi::sim::fe
