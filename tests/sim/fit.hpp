// Small fits shared by the SPH verification tests.
#pragma once

#include <utility>
#include <vector>

namespace hvi::sim::testing {

// Least-squares slope dx/dt of (t, x) points; 0 when all t are equal. A front's
// speed from the arrival times at gauges along its path.
inline double least_squares_slope(const std::vector<std::pair<double, double>>& pts) {
  if (pts.empty()) return 0.0;
  double mt = 0, mx = 0;
  for (auto [t, x] : pts) mt += t, mx += x;
  mt /= static_cast<double>(pts.size());
  mx /= static_cast<double>(pts.size());
  double sxy = 0, sxx = 0;
  for (auto [t, x] : pts) sxy += (t - mt) * (x - mx), sxx += (t - mt) * (t - mt);
  return sxx > 0 ? sxy / sxx : 0.0;
}

}  // namespace hvi::sim::testing
