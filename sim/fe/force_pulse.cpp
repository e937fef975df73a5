// The FE force pulse (see force_pulse.hpp for the contract).
#include "sim/fe/force_pulse.hpp"

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "sim/fe/grid_locate.hpp"

namespace hvi::sim::fe {

std::function<double(double)> pulse_history(const ForcePulseSpec& spec) {
  const double A = spec.amplitude_n, T = spec.duration_s, rise = spec.rise_s;
  if (!(A > 0.0)) throw InputError("force.amplitude_n", "expected a peak force > 0 N");
  if (!(T > 0.0)) throw InputError("force.duration_s", "expected a duration > 0 s");
  if (spec.shape == "hann")
    return [A, T](double tt) {
      if (tt <= 0.0 || tt >= T) return 0.0;
      const double sv = std::sin(std::numbers::pi * tt / T);
      return A * sv * sv;
    };
  if (spec.shape == "step-release") {
    if (!ForcePulseSpec::rise_ok(rise, T))
      throw InputError("force.rise_s", "expected 0 <= rise_s < duration_s for step-release");
    return [A, T, rise](double tt) {
      if (tt < 0.0 || tt >= T) return 0.0;
      if (tt < rise) return A * tt / rise;
      return A * (T - tt) / (T - rise);
    };
  }
  throw InputError("force.shape", "expected hann or step-release, got '" + spec.shape + "'");
}

std::vector<NodalForce> pulse_weights(const Grid& g, const MirrorPlanes& mirrors, double y,
                                      double z) {
  const auto cy = locate_on_axis(grid_coordinate(y, g.y0, g.hy), g.ny);
  const auto cz = locate_on_axis(grid_coordinate(z, g.z0, g.hz), g.nz);
  if (!cy || !cz) throw InputError("impact", "the force point lies outside the FE plate");
  const int j = cy->index, k = cz->index;
  if (g.has_hole() && g.in_hole(j, k))
    throw InputError("force", "the force point lies inside the SPH region");
  const double eta = cy->local, zeta = cz->local;
  // On a symmetry plane the mirror image carries the other half.
  double share = 1.0;
  const double tol = 1e-9;
  if (mirrors.y && std::abs(y - g.y0) <= tol * g.hy) share *= 0.5;
  if (mirrors.z && std::abs(z - g.z0) <= tol * g.hz) share *= 0.5;
  const double wts[4] = {(1 - eta) * (1 - zeta), (1 - eta) * zeta, eta * (1 - zeta), eta * zeta};
  const std::size_t nn[4] = {g.node(0, j, k), g.node(0, j, k + 1), g.node(0, j + 1, k),
                             g.node(0, j + 1, k + 1)};
  std::vector<NodalForce> out;
  for (int q = 0; q < 4; ++q)
    if (wts[q] > 0.0) out.push_back({nn[q], {share * wts[q], 0.0, 0.0}});
  return out;
}

}  // namespace hvi::sim::fe
