#pragma once
// Failure: the maximum principal tensile stress criterion of the paper (section
// 2.1 (iii)): a particle fails when the largest eigenvalue of its full stress
// sigma = -p I + s (tension positive) exceeds the material's failure stress
// (185 MPa for the Al 1100 projectile, 400 MPa for the Al 2024 target). Failure
// is permanent (damage 0 -> 1). A failed particle "can endure compression only":
// the solver zeroes its deviatoric stress and clips its pressure at p >= 0, so
// it carries no tension and no shear. NoFailure evaluates nothing.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/material.hpp"
#include "sim/models/tensor.hpp"

namespace hvi::sim::models {

// Eigenvalues of a symmetric 3x3 tensor in descending order (closed form:
// trigonometric solution of the characteristic cubic; accuracy ~1e-14 of the
// tensor's norm for distinct eigenvalues, ~1e-8 near a double root, ample for
// a failure threshold).
inline std::array<double, 3> principal_stresses(const Sym6& a) {
  const double p1 = a[XY] * a[XY] + a[XZ] * a[XZ] + a[YZ] * a[YZ];
  const double q = trace(a) / 3.0;
  const double bxx = a[XX] - q, byy = a[YY] - q, bzz = a[ZZ] - q;
  const double p2 = bxx * bxx + byy * byy + bzz * bzz + 2.0 * p1;
  const double scale = std::abs(q) + std::sqrt(p2);
  if (p2 <= 1e-30 * scale * scale) return {q, q, q};
  const double p = std::sqrt(p2 / 6.0);
  // det((A - qI)/p) / 2
  const double det = bxx * (byy * bzz - a[YZ] * a[YZ]) - a[XY] * (a[XY] * bzz - a[YZ] * a[XZ]) +
                     a[XZ] * (a[XY] * a[YZ] - byy * a[XZ]);
  const double r = std::clamp(det / (2.0 * p * p * p), -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  const double e1 = q + 2.0 * p * std::cos(phi);
  const double e3 = q + 2.0 * p * std::cos(phi + 2.0 * std::numbers::pi / 3.0);
  const double e2 = 3.0 * q - e1 - e3;
  return {e1, e2, e3};
}

inline double max_principal_stress(const Sym6& a) {
  return principal_stresses(a)[0];
}

struct PrincipalStressFailure {
  double failure_stress = 0.0;  // Pa
};
struct NoFailure {};

inline PrincipalStressFailure principal_stress_failure(const Material& m) {
  return {m.failure_stress_pa};
}

inline bool fails(const PrincipalStressFailure& f, const Sym6& sigma) {
  // Cheap reject first: the largest principal stress is at most the largest
  // Gershgorin bound.
  const double g = std::max({sigma[XX] + std::abs(sigma[XY]) + std::abs(sigma[XZ]),
                             sigma[YY] + std::abs(sigma[XY]) + std::abs(sigma[YZ]),
                             sigma[ZZ] + std::abs(sigma[XZ]) + std::abs(sigma[YZ])});
  if (g <= f.failure_stress) return false;
  return max_principal_stress(sigma) > f.failure_stress;
}
inline bool fails(const NoFailure&, const Sym6&) {
  return false;
}

}  // namespace hvi::sim::models
