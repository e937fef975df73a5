#pragma once
// Nonlinear least-squares refinement of the spot with Ceres.
//
// WHY: the image peak is only as good as its pixel and the pair-likelihood
// widths; the arrival times themselves determine the spot to a fraction of a
// millimetre. Fitting them directly also yields a covariance (the error bars an
// engineer needs) and residuals (which expose a wrong pick).
//
// Maths contract. Unknowns theta = (y, z, t0[, v]). For observation i,
//
//   r_i(theta) = (t0 + T(d_i; 1/v) - t_i) / sigma_i,   d_i = |(y, z) - s_i|,
//
// with T from travel_time.hpp (T = d / v for Eq. 19). Minimise
// sum_i rho(r_i^2) with rho a Huber or Cauchy loss of scale `loss_scale`
// (in units of sigma_i, so the scale follows the arrival uncertainty) or the
// plain square. Internally t0 and 1/v are scaled to metres / dimensionless
// (c0 = v_ref t0, q = v_ref / v) so the normal equations are well conditioned.
// The covariance is Ceres' (J^T J)^-1 at the solution (a priori: the sigma_i are
// taken as true); `rms_residual_s` is sqrt(mean((t0 + T_i - t_i)^2)) and
// `chi2` = sum r_i^2 with `dof` = n - (3 or 4) degrees of freedom.
//
// Near d_i = 0 (spot exactly on a sensor) d_i is not differentiable; the cost
// function returns a zero position gradient there, which is the minimum-norm
// subgradient, and the other sensors carry the position.
#include <Eigen/Core>
#include <vector>

#include <ceres/sized_cost_function.h>

#include "locate/observations.hpp"
#include "locate/travel_time.hpp"

namespace hvi::locate {

enum class Loss { none, huber, cauchy };

struct RefineOptions {
  double speed_m_s = 5300.0;    // fixed speed, or the start value with estimate_speed
  bool estimate_speed = false;  // --speed auto
  Loss loss = Loss::huber;
  double loss_scale = 3.0;  // in sigma units
  int max_iterations = 100;
  TravelTimeModel model;  // Eq. 19 by default
};

struct RefineStart {
  double y_m = 0.0, z_m = 0.0;
};

struct RefineSummary {
  bool converged = false;
  double y_m = 0.0, z_m = 0.0, t0_s = 0.0, speed_m_s = 0.0;
  // Covariance of (y, z, t0, v) [m, m, s, m/s]; the v row/column is zero for a
  // fixed speed. covariance_ok is false when J^T J is rank deficient (e.g. the
  // spot on the line of collinear sensors); the sigmas are then +inf in the
  // undetermined directions' components.
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  bool covariance_ok = false;
  double sigma_y_m = 0.0, sigma_z_m = 0.0, sigma_t0_s = 0.0, sigma_speed_m_s = 0.0;
  std::vector<double> residuals_s;  // t0 + T_i - t_i, per observation
  double rms_residual_s = 0.0;
  double chi2 = 0.0;  // sum of squared whitened residuals (before the loss)
  double cost = 0.0;  // robust cost at the solution (Ceres convention, 1/2 sum rho)
  int dof = 0;
  int iterations = 0;
  double wall_s = 0.0;
};

// Needs at least 3 observations (4 with estimate_speed); throws InputError otherwise.
RefineSummary refine(const std::vector<Observation>& observations, const RefineStart& start,
                     const RefineOptions& options, bool compute_covariance = true);

// The residual r_i of one observation, with an analytic Jacobian. Parameter
// blocks: position (y, z) [m], c0 = v_ref t0 [m], q = v_ref / v [-].
class ArrivalCost final : public ceres::SizedCostFunction<1, 2, 1, 1> {
 public:
  ArrivalCost(const Observation& obs, double v_ref, const TravelTimeModel* model)
      : obs_(obs), v_ref_(v_ref), model_(model) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Observation obs_;
  double v_ref_;
  const TravelTimeModel* model_;
};

}  // namespace hvi::locate
