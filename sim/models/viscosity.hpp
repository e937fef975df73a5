#pragma once
// Artificial viscosity: what turns a shock into a few spacings of smooth compression instead
// of post-shock ringing. Monaghan's form (Monaghan 1992, Eq. 4.2 there; docs/sph.md) for a pair
// of particles i, j approaching each other:
//   mu_ij = h v_ij . x_ij / (r_ij^2 + 0.01 h^2)   (v_ij . x_ij < 0, else 0)
//   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij,   c_ij, rho_ij the pair means,
// added to the pair's stress term as -Pi_ij I. alpha (bulk, linear in mu) damps ringing behind
// the front; beta (quadratic, von Neumann-Richtmyer) stops particles interpenetrating in a
// strong shock. The scene names them (physics.viscosity_alpha, _beta); 0 and 0 switch the
// viscosity off. The same mu sets the viscous part of the CFL signal speed (Eq. 14):
//   c_sig,i = c_i + max_j |v_ij| + 1.2 (alpha c_i + beta max_j |mu_ij|).
// The functions are the pair loop's own (sim/sph/pair_kernel.hpp calls them inside its SIMD
// loop): written branch-free so that the loop stays vectorised.

namespace hvi::sim::models {

struct MonaghanViscosity {
  double alpha = 1.0;  // linear coefficient
  double beta = 2.0;   // quadratic coefficient
  bool active() const { return alpha > 0 || beta > 0; }
};

// mu_ij from h, v_ij . x_ij, r_ij^2 and eta^2 = 0.01 h^2; 0 for a receding pair.
[[gnu::always_inline]] inline double approach_rate(double h, double v_dot_x, double r2,
                                                   double eta2) {
  return h * (v_dot_x < 0.0 ? v_dot_x : 0.0) / (r2 + eta2);
}

// Pi_ij for mu_ij, the two sound speeds and the two densities.
[[gnu::always_inline]] inline double viscous_pressure(const MonaghanViscosity& v, double mu,
                                                      double ci, double cj, double rhoi,
                                                      double rhoj) {
  return (-v.alpha * 0.5 * (ci + cj) * mu + v.beta * mu * mu) * 2.0 / (rhoi + rhoj);
}

// The CFL signal speed of particle i from its largest |v_ij| and |mu_ij| over neighbours.
[[gnu::always_inline]] inline double signal_speed(const MonaghanViscosity& v, double ci,
                                                  double max_speed, double max_mu) {
  return ci + max_speed + 1.2 * (v.alpha * ci + v.beta * max_mu);
}

}  // namespace hvi::sim::models
