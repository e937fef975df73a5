#include "locate/refine.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <ceres/ceres.h>
#include <fmt/core.h>

#include "core/error.hpp"

namespace hvi::locate {

bool ArrivalCost::Evaluate(double const* const* p, double* r, double** jac) const {
  const double dy = p[0][0] - obs_.y_m, dz = p[0][1] - obs_.z_m;
  const double d = std::hypot(dy, dz);
  const double c0 = p[1][0], q = p[2][0];
  const double s = q / v_ref_;  // slowness
  const double inv_sigma = 1.0 / obs_.sigma_s;
  r[0] = (c0 / v_ref_ + model_->time_s(d, s) - obs_.arrival_s) * inv_sigma;
  if (jac != nullptr) {
    if (jac[0] != nullptr) {
      const double g = d > 0.0 ? model_->dtime_dd(d, s) * inv_sigma / d : 0.0;
      jac[0][0] = g * dy;
      jac[0][1] = g * dz;
    }
    if (jac[1] != nullptr) jac[1][0] = inv_sigma / v_ref_;
    if (jac[2] != nullptr) jac[2][0] = model_->dtime_ds(d) * inv_sigma / v_ref_;
  }
  return true;
}

RefineSummary refine(const std::vector<Observation>& obs, const RefineStart& start,
                     const RefineOptions& options, bool compute_covariance) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::size_t n_params = options.estimate_speed ? 4 : 3;
  if (obs.size() < n_params)
    throw InputError(
        "sensors", fmt::format("{} usable sensors, at least {} are needed{}", obs.size(), n_params,
                               options.estimate_speed ? " with --speed auto" : ""));
  const double v_ref = options.speed_m_s;
  if (!std::isfinite(v_ref) || !(v_ref > 0.0))
    throw InputError("--speed", "must be positive and finite");

  double pos[2] = {start.y_m, start.z_m};
  double q = 1.0;
  // Start t0 at the mean offset implied by the start point.
  double c0 = 0.0;
  for (const auto& o : obs)
    c0 +=
        o.arrival_s - options.model.time_s(std::hypot(pos[0] - o.y_m, pos[1] - o.z_m), 1.0 / v_ref);
  c0 = v_ref * c0 / static_cast<double>(obs.size());

  ceres::Problem::Options popt;
  popt.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  popt.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(popt);
  for (const auto& o : obs) {
    ceres::LossFunction* loss = nullptr;
    if (options.loss == Loss::huber) loss = new ceres::HuberLoss(options.loss_scale);
    if (options.loss == Loss::cauchy) loss = new ceres::CauchyLoss(options.loss_scale);
    problem.AddResidualBlock(new ArrivalCost(o, v_ref, &options.model), loss, pos, &c0, &q);
  }
  if (!options.estimate_speed) {
    problem.SetParameterBlockConstant(&q);
  } else {
    // Physical speeds only: 100 m/s to 100 km/s.
    problem.SetParameterLowerBound(&q, 0, v_ref / 1e5);
    problem.SetParameterUpperBound(&q, 0, v_ref / 100.0);
  }

  ceres::Solver::Options sopt;
  sopt.linear_solver_type = ceres::DENSE_QR;
  sopt.max_num_iterations = options.max_iterations;
  sopt.function_tolerance = 1e-14;
  sopt.gradient_tolerance = 1e-14;
  sopt.parameter_tolerance = 1e-12;
  sopt.num_threads = 1;
  sopt.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(sopt, &problem, &sum);

  RefineSummary out;
  out.converged = sum.termination_type == ceres::CONVERGENCE;
  out.iterations = static_cast<int>(sum.iterations.size());
  out.cost = sum.final_cost;
  out.y_m = pos[0];
  out.z_m = pos[1];
  out.t0_s = c0 / v_ref;
  out.speed_m_s = v_ref / q;
  out.dof = static_cast<int>(obs.size()) - static_cast<int>(n_params);
  const double s = q / v_ref;
  double ss = 0.0;
  for (const auto& o : obs) {
    const double d = std::hypot(pos[0] - o.y_m, pos[1] - o.z_m);
    const double res = out.t0_s + options.model.time_s(d, s) - o.arrival_s;
    out.residuals_s.push_back(res);
    ss += res * res;
    out.chi2 += (res / o.sigma_s) * (res / o.sigma_s);
  }
  out.rms_residual_s = std::sqrt(ss / static_cast<double>(obs.size()));

  if (compute_covariance) {
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.min_reciprocal_condition_number = 1e-12;
    copt.null_space_rank = 0;
    copt.num_threads = 1;
    ceres::Covariance cov(copt);
    std::vector<const double*> blocks = {pos, &c0};
    if (options.estimate_speed) blocks.push_back(&q);
    const auto inf = std::numeric_limits<double>::infinity();
    if (cov.Compute(blocks, &problem)) {
      const int k = static_cast<int>(blocks.size()) + 1;
      Eigen::MatrixXd c(k, k);
      cov.GetCovarianceMatrix(blocks, c.data());  // row-major == col-major (symmetric)
      // Back to physical units: t0 = c0 / v_ref, v = v_ref / q  (dv/dq = -v_ref / q^2).
      Eigen::MatrixXd jt = Eigen::MatrixXd::Zero(4, k);
      jt(0, 0) = 1.0;
      jt(1, 1) = 1.0;
      jt(2, 2) = 1.0 / v_ref;
      if (options.estimate_speed) jt(3, 3) = -v_ref / (q * q);
      out.covariance = jt * c * jt.transpose();
      out.covariance_ok = true;
      out.sigma_y_m = std::sqrt(std::max(out.covariance(0, 0), 0.0));
      out.sigma_z_m = std::sqrt(std::max(out.covariance(1, 1), 0.0));
      out.sigma_t0_s = std::sqrt(std::max(out.covariance(2, 2), 0.0));
      out.sigma_speed_m_s = std::sqrt(std::max(out.covariance(3, 3), 0.0));
    } else {
      out.covariance_ok = false;
      out.sigma_y_m = out.sigma_z_m = out.sigma_t0_s = inf;
      out.sigma_speed_m_s = options.estimate_speed ? inf : 0.0;
    }
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace hvi::locate
