#pragma once
// The locator: sensors and arrivals in, the impact spot with error bars out.
//
// WHY: one entry point that strings the pieces together the way an SHM engineer
// would by hand, with every decision written down:
//   1. join sensors and arrivals; dead channels are rejected (observations.hpp);
//   2. with --speed auto, a coarse start: on a 128-pixel grid over the region,
//      t_i = t0 + T(d_i; s) is linear in (t0, s) at a fixed pixel, so the best
//      (t0, s) and its residual follow in closed form; the best pixels seed a
//      Ceres fit with the speed free, which fixes the image speed;
//   3. the delay-and-sum image (delay_and_sum.hpp, Eq. 19) at that speed;
//   4. Ceres refinement (refine.hpp) from the image peak and the next best
//      separate peaks (pseudo-spots); the lowest robust cost wins;
//   5. outlier screening by leave-one-out (screening.hpp), then the final fit
//      and, if a sensor was rejected, the image again without it;
//   6. with exactly as many sensors as unknowns the fit is exact and the
//      hyperbolae can cross twice: every exact solution found from the image
//      peaks and a 7 x 7 grid of starts over three times the region is listed
//      in `candidates`, and a warning says the solution may be ambiguous.
//
// Uncertainty contract: sigma_y_m, sigma_z_m are the a priori standard
// deviations from the Ceres covariance with the arrival sigmas of
// observations.hpp. If the residuals are improbably large for those sigmas
// (chi2 above its 99.9 % quantile for dof >= 1), the covariance is inflated by
// chi2 / dof and a warning says so (`uncertainty_scale` > 1 in the JSON).
// A linearised covariance misses curved valleys: a source beside or outside
// the array, where range trades off with t0 and speed. So the profile
// likelihood chi2_p(y, z) (ProfileRegion) is mapped on an 81 x 81 grid around
// the fit, its half-width doubled from 4 sigma until the 2-sigma region
// (chi2_p <= min + 4 scale) lies inside (at most 8 doublings); each sigma is
// the larger of the covariance's and half the distance from the fit to the far
// end of the 2-sigma region (chi2_p <= min + 4 scale) along that axis, plus half
// a grid step (for a parabolic profile both are the same; a skewed valley's
// long side is covered). A warning says when the profile widened the sigmas by over 1.5 x
// or the region is unbounded; a grid point better than the fit by more than 1
// restarts the refinement there (the fit had found a local minimum).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/types.hpp"
#include "locate/delay_and_sum.hpp"
#include "locate/observations.hpp"
#include "locate/refine.hpp"
#include "locate/screening.hpp"
#include "locate/travel_time.hpp"

namespace hvi::locate {

struct Options {
  std::optional<double> speed_m_s;  // empty: estimate it (--speed auto)
  std::optional<Region> region;     // empty: default_region(sensors, 0.2)
  std::optional<double> pixel_m;    // empty: the region's longer side / 500
  Fusion fusion = Fusion::sum;
  UncertaintyOptions uncertainty;
  Loss loss = Loss::huber;
  double loss_scale = 3.0;  // sigma units
  ScreeningOptions screening;
  std::optional<ShockSpeedProfile> near_field;  // Eq. 18, off by default
  std::size_t max_starts = 5;                   // image peaks tried by the refinement
  double auto_speed_min_m_s = 1000.0, auto_speed_max_m_s = 12000.0;
  int threads = 0;  // image threads, 0: OpenMP default
  // Work bound: the screening refits every leave-one-out subset, so the time
  // grows as the square of the sensors (300 take ~5 s on the EPYC, 2000 minutes).
  std::size_t max_sensors = 256;
  // Names used in error messages (file names from the command line).
  std::string sensors_where = "sensors", arrivals_where = "arrivals";
};

// Positions are metres: a layout spanning more than any spacecraft panel
// (20 m) is almost surely millimetres in a y_m column. An InputError for
// `where` then; locate() checks it first. Returns the span (m).
double check_sensor_span(const std::vector<Sensor>& sensors, const std::string& where);

struct Candidate {
  double y_m = 0.0, z_m = 0.0, t0_s = 0.0, speed_m_s = 0.0, rms_residual_s = 0.0;
};

// The profile likelihood of the spot: chi2_p(y, z) = chi2 minimised over t0 (and
// the speed with --speed auto, within its search range) at each point of a grid
// around the fit, in closed form (both enter the arrival times linearly).
struct ProfileRegion {
  double y_lo_m = 0.0, y_hi_m = 0.0, z_lo_m = 0.0, z_hi_m = 0.0;  // chi2_p <= min + 4 scale
  double half_width_m = 0.0;  // the grid's half-width around the fit
  int grid = 0;               // points per side
  bool unbounded = false;     // the 2-sigma region reaches the grid's largest extent
  double chi2_min = 0.0;      // the lowest chi2_p on the grid
  double seconds = 0.0;
};

struct Summary {
  double y_m = 0.0, z_m = 0.0;
  double sigma_y_m = 0.0, sigma_z_m = 0.0, cov_yz_m2 = 0.0;
  bool covariance_ok = false;
  double uncertainty_scale = 1.0;  // sqrt of the inflation factor, 1 = a priori
  double speed_m_s = 0.0, sigma_speed_m_s = 0.0;
  bool speed_estimated = false;
  double t0_s = 0.0, sigma_t0_s = 0.0;
  double rms_residual_s = 0.0, chi2 = 0.0;
  int dof = 0;
  std::vector<Observation> used;    // observations of the final fit
  std::vector<double> residuals_s;  // per used observation
  std::vector<std::string> sensors_used, sensors_rejected;
  std::vector<Rejection> rejections;  // dead and outliers, with reasons
  Peak image_peak;
  Image image;                        // final image (used sensors, final speed)
  std::vector<Candidate> candidates;  // filled when the solution may be ambiguous
  ProfileRegion profile;
  std::vector<std::string> warnings;
  double image_s = 0.0, refine_s = 0.0, total_s = 0.0;
  Fusion fusion = Fusion::sum;
};

// Throws InputError for bad inputs (named by options.*_where or the option),
// sensors spanning more than 20 m (millimetres in a metre column),
// fewer than 3 usable sensors (4 with --speed auto), or a bad speed (outside
// 10 m/s .. 100 km/s, or not finite).
Summary locate(const std::vector<Sensor>& sensors, const std::vector<Arrival>& arrivals,
               const Options& options);

// location.json: the keys of DESIGN.md (y_m, z_m, sigma_y_m, sigma_z_m,
// speed_m_s, rms_residual_s, sensors_used, sensors_rejected, image_peak {y_m,
// z_m}) plus extensions (t0_s, sigma_t0_s, sigma_speed_m_s, speed_estimated,
// cov_yz_m2, chi2, dof, uncertainty_scale, residuals, rejections, candidates,
// warnings, fusion, pixel_m, region, timing_s). A sigma that is not determined
// (rank-deficient geometry) is written as null, with covariance_ok false.
nlohmann::json to_json(const Summary& summary);

}  // namespace hvi::locate
