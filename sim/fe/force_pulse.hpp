#pragma once
// The prescribed force pulse on the FE plate (pencil-lead break, a low-velocity
// hit): its history in time and the front-face nodes that carry it.
//
// Why here and not in the scene: the scene states the pulse (sim/scene.hpp
// ForcePulseSpec, including the range of rise_s, rise_ok); turning it into a
// function of time and into nodal weights is the FE's discretisation of it.
//
// Contract.
// - history(spec): "hann": A sin^2(pi t / T) for 0 < t < T; "step-release": a
//   linear ramp to A over rise_s, then a linear release to 0 at T; 0 outside.
//   Throws InputError for A <= 0, T <= 0, !ForcePulseSpec::rise_ok (step-release)
//   or an unknown shape.
// - The force is normal (+x, into the plate) on the front face at (y, z),
//   distributed with the face's bilinear shape functions, halved per symmetry
//   plane through the point (the model carries its share). Throws InputError
//   when the point is off the plate or inside the cut-out.
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "sim/fe/gauge.hpp"
#include "sim/fe/grid.hpp"
#include "sim/scene.hpp"

namespace hvi::sim::fe {

// A force on one node (N, or a weight of a unit force).
struct NodalForce {
  std::size_t node;
  std::array<double, 3> f;
};

std::function<double(double)> pulse_history(const ForcePulseSpec& spec);

// The share of a unit +x force at (y, z) on the front face carried by each node.
std::vector<NodalForce> pulse_weights(const Grid& g, const MirrorPlanes& mirrors, double y,
                                      double z);

}  // namespace hvi::sim::fe
