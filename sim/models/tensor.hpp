#pragma once
// Symmetric 3x3 tensors (stress, strain rate) stored as six components in the
// order xx, yy, zz, xy, xz, yz, and full 3x3 tensors (velocity gradient
// L[a][b] = dv_a/dx_b) stored row-major as nine. Shared by the models and the
// SPH solver so that the component order is defined once.
#include <array>
#include <cmath>

namespace hvi::sim::models {

using Sym6 = std::array<double, 6>;
enum : int { XX = 0, YY = 1, ZZ = 2, XY = 3, XZ = 4, YZ = 5 };

inline double trace(const Sym6& a) {
  return a[XX] + a[YY] + a[ZZ];
}
// a : b (double contraction) of two symmetric tensors.
inline double ddot(const Sym6& a, const Sym6& b) {
  return a[XX] * b[XX] + a[YY] * b[YY] + a[ZZ] * b[ZZ] +
         2.0 * (a[XY] * b[XY] + a[XZ] * b[XZ] + a[YZ] * b[YZ]);
}
// Von Mises equivalent of a deviatoric tensor: sqrt(3/2 s:s).
inline double von_mises(const Sym6& s) {
  return std::sqrt(1.5 * ddot(s, s));
}

}  // namespace hvi::sim::models
