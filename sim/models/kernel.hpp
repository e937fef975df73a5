#pragma once
// The smoothing function of SPH: the cubic B-spline of Eq. 13 in 3D,
//   W(R, h) = 3 / (2 pi h^3) * { 2/3 - R^2 + R^3/2   (0 <= R < 1)
//                                (2 - R)^3 / 6        (1 <= R < 2)
//                                0                    (R >= 2) },   R = r / h,
// normalised so that its integral over space is 1, with compact support 2h.
// gradW is the gradient with respect to the first point, grad_i W(x_i - x_j);
// it is antisymmetric in (i, j), which makes the symmetric SPH sums conserve
// momentum exactly.
#include <numbers>

namespace hvi::sim::models {

struct CubicSpline3D {
  double h = 0.0;

  double norm() const { return 3.0 / (2.0 * std::numbers::pi * h * h * h); }
  double support() const { return 2.0 * h; }

  double w(double r) const {
    const double q = r / h;
    if (q < 1.0) return norm() * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return norm() * t * t * t / 6.0;
    }
    return 0.0;
  }

  // dW/dr (not divided by r).
  double dw_dr(double r) const {
    const double q = r / h;
    if (q < 1.0) return norm() / h * (-2.0 * q + 1.5 * q * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return -norm() / h * 0.5 * t * t;
    }
    return 0.0;
  }

  // (1/r) dW/dr, finite at r = 0: grad W = f * (x_i - x_j).
  double grad_factor(double r) const {
    const double q = r / h;
    if (q < 1.0) return norm() / (h * h) * (-2.0 + 1.5 * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return -norm() / h * 0.5 * t * t / r;
    }
    return 0.0;
  }

  // grad_i W(x_i - x_j) with d = x_i - x_j.
  void grad(double dx, double dy, double dz, double out[3]) const;
};

inline void CubicSpline3D::grad(double dx, double dy, double dz, double out[3]) const {
  const double r2 = dx * dx + dy * dy + dz * dz;
  double f = 0.0;
  if (r2 < 4.0 * h * h) {
    const double r = __builtin_sqrt(r2);
    f = grad_factor(r);
  }
  out[0] = f * dx;
  out[1] = f * dy;
  out[2] = f * dz;
}

}  // namespace hvi::sim::models
