#pragma once
// Artificial stress (Gray, Monaghan & Swift 2001; Monaghan 2000): what keeps particles in
// tension from clumping into pairs (the SPH tensile instability). Each particle carries
//   R_i = -epsilon sum over the tensile principal stresses sigma'_k > 0 of
//         sigma'_k / rho_i^2 n_k (x) n_k          (n_k the principal directions),
// and a pair adds f_ij^n (R_i + R_j) to its stress term, f_ij = W(r_ij) / W(dx), n = 4: a
// repulsion between close neighbours only where the material is in tension. A fluid (no
// strength model) has sigma = -p I: R = epsilon p / rho^2 I for p < 0. The scene names
// epsilon (physics.artificial_stress); 0 switches it off and nothing below is evaluated.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "sim/models/tensor.hpp"

namespace hvi::sim::models {

struct ArtificialStress {
  double epsilon = 0.0;  // 0: off
  bool active() const { return epsilon > 0; }
};

// R of a particle with full stress sigma (tension positive) and density rho.
inline Sym6 artificial_stress(const ArtificialStress& a, const Sym6& sig, double rho) {
  Sym6 R{};
  // Cheap reject: no tension anywhere (Gershgorin).
  const double g = std::max({sig[XX] + std::abs(sig[XY]) + std::abs(sig[XZ]),
                             sig[YY] + std::abs(sig[XY]) + std::abs(sig[YZ]),
                             sig[ZZ] + std::abs(sig[XZ]) + std::abs(sig[YZ])});
  if (!(g > 0.0)) return R;
  const double ir2 = 1.0 / (rho * rho);
  Eigen::Matrix3d S;
  S << sig[XX], sig[XY], sig[XZ], sig[XY], sig[YY], sig[YZ], sig[XZ], sig[YZ], sig[ZZ];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(S);
  const auto& ev = es.eigenvalues();
  const auto& Q = es.eigenvectors();
  for (int k = 0; k < 3; ++k) {
    if (ev[k] <= 0.0) continue;
    const double rk = -a.epsilon * ev[k] * ir2;
    R[XX] += rk * Q(0, k) * Q(0, k);
    R[YY] += rk * Q(1, k) * Q(1, k);
    R[ZZ] += rk * Q(2, k) * Q(2, k);
    R[XY] += rk * Q(0, k) * Q(1, k);
    R[XZ] += rk * Q(0, k) * Q(2, k);
    R[YZ] += rk * Q(1, k) * Q(2, k);
  }
  return R;
}

// The isotropic R of a fluid at pressure p (compression positive).
inline double artificial_pressure(const ArtificialStress& a, double p, double rho) {
  const double ir2 = 1.0 / (rho * rho);
  return p < 0.0 ? a.epsilon * p * ir2 : 0.0;
}

// f_ij^4 from W(r_ij) and 1 / W(dx): the pair loop's weight of R_i + R_j.
[[gnu::always_inline]] inline double artificial_stress_weight(double w, double inv_w_dx) {
  const double fr = w * inv_w_dx;
  return (fr * fr) * (fr * fr);
}

}  // namespace hvi::sim::models
