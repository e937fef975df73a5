#pragma once
// Sensor screening: which observations the location may trust.
//
// WHY: in an HVI test a sensor can die (debris, a broken lead) or a picker can
// lock onto noise or a later mode. One such arrival drags a least-squares fit
// by millimetres while inflating every residual a little, so it must be found
// and removed, and the user told which sensor it was.
//
// Contract.
//  * Dead: no arrival row, no time, or quality 0 (join_observations). Always
//    rejected; no statistics needed.
//  * Outlier, by leave-one-out: with n live observations and p unknowns
//    (3, or 4 with --speed auto), while n - 1 - p >= 1:
//      for every i fit the other n - 1 (robust loss, started at the current
//      solution) and predict t_i; take i* whose removal leaves the smallest
//      chi2_{-i}. Its prediction error e = t_i* - pred, standardised
//      z = |e| / sqrt(sigma_i*^2 + var(pred)), is compared with the scatter of the
//      others, s = max(1, sqrt(chi2_{-i*} / dof_{-i*})) (s > 1 when the stated
//      sigmas are too small, which then widens the threshold). Reject i* when
//      z > threshold * s (default threshold 5, i.e. 5 sigma), then repeat.
//    Identification needs dof >= 2 before removal (5 sensors for (y, z, t0),
//    6 with the speed): with dof = 1 a wrong arrival is detectable (chi2) but
//    not attributable, and nothing is rejected.
#include <string>
#include <vector>

#include "locate/observations.hpp"
#include "locate/refine.hpp"

namespace hvi::locate {

struct ScreeningOptions {
  bool reject_outliers = true;
  double threshold = 5.0;
  int max_rejections = -1;  // -1: as many as the degrees of freedom allow
};

struct Rejection {
  std::string id;
  std::string reason;    // "dead" or "outlier"
  double z_score = 0.0;  // outliers: standardised leave-one-out error
  double error_s = 0.0;  // outliers: t_i - predicted
};

struct ScreeningSummary {
  std::vector<Observation> used;
  std::vector<Rejection> rejected;  // outliers only (dead ones come from the join)
  RefineSummary fit;                // the fit on `used`
};

// `fit` is a converged fit on all `observations` (it seeds the leave-one-out fits).
ScreeningSummary screen_outliers(const std::vector<Observation>& observations,
                                 const RefineSummary& fit, const RefineOptions& refine_options,
                                 const ScreeningOptions& options);

}  // namespace hvi::locate
