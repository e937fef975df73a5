#include "locate/screening.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hvi::locate {

ScreeningSummary screen_outliers(const std::vector<Observation>& observations,
                                 const RefineSummary& fit, const RefineOptions& refine_options,
                                 const ScreeningOptions& options) {
  ScreeningSummary out;
  out.used = observations;
  out.fit = fit;
  if (!options.reject_outliers) return out;
  const int p = refine_options.estimate_speed ? 4 : 3;
  int budget = options.max_rejections;
  while (budget != 0 && static_cast<int>(out.used.size()) - 1 - p >= 1) {
    const std::size_t n = out.used.size();
    RefineOptions ro = refine_options;
    ro.speed_m_s = out.fit.speed_m_s;
    double best_chi2 = std::numeric_limits<double>::infinity();
    std::size_t best = n;
    RefineSummary best_fit;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<Observation> rest;
      rest.reserve(n - 1);
      for (std::size_t k = 0; k < n; ++k)
        if (k != i) rest.push_back(out.used[k]);
      RefineSummary f = refine(rest, {out.fit.y_m, out.fit.z_m}, ro, true);
      if (f.chi2 < best_chi2) {
        best_chi2 = f.chi2;
        best = i;
        best_fit = f;
      }
    }
    if (best == n) break;
    const Observation& o = out.used[best];
    const double d = std::hypot(best_fit.y_m - o.y_m, best_fit.z_m - o.z_m);
    const double s = 1.0 / best_fit.speed_m_s;
    const double pred = best_fit.t0_s + refine_options.model.time_s(d, s);
    const double e = o.arrival_s - pred;
    // var(pred) from the leave-one-out covariance: gradient of t0 + T(d) in (y, z, t0, v).
    double var_pred = 0.0;
    if (best_fit.covariance_ok) {
      Eigen::Vector4d g = Eigen::Vector4d::Zero();
      const double dtdd = refine_options.model.dtime_dd(d, s);
      if (d > 0.0) {
        g(0) = dtdd * (best_fit.y_m - o.y_m) / d;
        g(1) = dtdd * (best_fit.z_m - o.z_m) / d;
      }
      g(2) = 1.0;
      g(3) = -refine_options.model.dtime_ds(d) * s * s;  // d/dv of s (d - R)_+
      var_pred = g.dot(best_fit.covariance * g);
    }
    const double z = std::abs(e) / std::sqrt(o.sigma_s * o.sigma_s + var_pred);
    const int dof_rest = static_cast<int>(n) - 1 - p;
    const double scatter = std::max(1.0, std::sqrt(best_fit.chi2 / std::max(dof_rest, 1)));
    if (!(z > options.threshold * scatter)) break;
    out.rejected.push_back({o.id, "outlier", z, e});
    out.used.erase(out.used.begin() + static_cast<std::ptrdiff_t>(best));
    out.fit = best_fit;
    if (budget > 0) --budget;
  }
  return out;
}

}  // namespace hvi::locate
