#pragma once
// Monte-Carlo accuracy and calibration of the whole locator (shared by the fast
// test and the heavy study).
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "locate/locator.hpp"
#include "tests/locate/test_support.hpp"

namespace hvi::locate::testing {

struct McResult {
  double median_m = 0.0, p95_m = 0.0;              // refined location error
  double image_median_m = 0.0, image_p95_m = 0.0;  // image-peak error
  double cover_y = 0.0, cover_z = 0.0;             // fraction |err| < 2 sigma (nominal 0.9545)
  double cover_2d = 0.0;                           // fraction Mahalanobis^2 < 5.991 (nominal 0.95)
  double image_ms = 0.0, refine_ms = 0.0;          // mean per trial
  int rejected = 0;
};

inline double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(k);
  return k + 1 < v.size() ? v[k] * (1 - f) + v[k + 1] * f : v[k];
}

inline McResult monte_carlo(const std::vector<Sensor>& sensors, double y, double z, double sigma_s,
                            int trials, unsigned seed, Options opt) {
  std::mt19937_64 rng(seed);
  opt.uncertainty.sigma_full_quality_s = sigma_s;
  opt.threads = 1;
  std::vector<double> err, img_err;
  int in_y = 0, in_z = 0, in_2d = 0;
  McResult r;
  for (int t = 0; t < trials; ++t) {
    const Summary s = locate(sensors, noisy_arrivals(sensors, y, z, sigma_s, rng), opt);
    const double ey = s.y_m - y, ez = s.z_m - z;
    err.push_back(std::hypot(ey, ez));
    img_err.push_back(std::hypot(s.image_peak.y_m - y, s.image_peak.z_m - z));
    in_y += std::abs(ey) < 2 * s.sigma_y_m;
    in_z += std::abs(ez) < 2 * s.sigma_z_m;
    const double det =
        s.sigma_y_m * s.sigma_y_m * s.sigma_z_m * s.sigma_z_m - s.cov_yz_m2 * s.cov_yz_m2;
    const double m2 = (ey * ey * s.sigma_z_m * s.sigma_z_m - 2 * ey * ez * s.cov_yz_m2 +
                       ez * ez * s.sigma_y_m * s.sigma_y_m) /
                      det;
    in_2d += m2 < 5.991;
    r.image_ms += s.image_s * 1e3 / trials;
    r.refine_ms += s.refine_s * 1e3 / trials;
    r.rejected += static_cast<int>(s.sensors_rejected.size());
  }
  r.median_m = quantile(err, 0.5);
  r.p95_m = quantile(err, 0.95);
  r.image_median_m = quantile(img_err, 0.5);
  r.image_p95_m = quantile(img_err, 0.95);
  r.cover_y = static_cast<double>(in_y) / trials;
  r.cover_z = static_cast<double>(in_z) / trials;
  r.cover_2d = static_cast<double>(in_2d) / trials;
  return r;
}

}  // namespace hvi::locate::testing
