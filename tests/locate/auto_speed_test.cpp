// Unknown speed with 5-6 sensors, sources anywhere near the array (inside,
// beside, outside): where position and speed trade off along a valley, the
// stated uncertainty must still cover the truth. Randomised layouts, fixed seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "locate/locator.hpp"
#include "tests/locate/test_support.hpp"

namespace hvi::locate {
namespace {

struct Case {
  std::vector<Sensor> sensors;
  double y, z;
};

// sensors_m: the array's side; sources in [-outside, side + outside]^2.
Case random_case(std::mt19937_64& rng, double outside) {
  const double side = 0.5;
  std::uniform_real_distribution<double> u(0.0, side), src(-outside, side + outside);
  std::uniform_int_distribution<int> count(5, 6);
  Case c;
  const int n = count(rng);
  while (static_cast<int>(c.sensors.size()) < n) {
    const Sensor s{fmt::format("s{}", c.sensors.size()), u(rng), u(rng)};
    bool far = true;
    for (const auto& o : c.sensors) far = far && std::hypot(o.y_m - s.y_m, o.z_m - s.z_m) > 0.05;
    if (far) c.sensors.push_back(s);
  }
  c.y = src(rng);
  c.z = src(rng);
  return c;
}

struct Coverage {
  double both = 0.0;      // fraction with |err_y| <= 2 sigma_y and |err_z| <= 2 sigma_z
  double median_z = 0.0;  // median |err| / sigma over both axes (0.674 if calibrated)
  double worst_z = 0.0;
};

Coverage coverage(double outside, double sigma_s, int cases, unsigned seed) {
  std::mt19937_64 rng(seed);
  int covered = 0;
  std::vector<double> z;
  for (int k = 0; k < cases; ++k) {
    const Case c = random_case(rng, outside);
    const auto arrivals = testing::noisy_arrivals(c.sensors, c.y, c.z, sigma_s, rng, 5000.0);
    Options o;
    o.uncertainty.sigma_full_quality_s = sigma_s;
    o.threads = 1;
    o.region = Region{-outside - 0.1, 0.6 + outside, -outside - 0.1, 0.6 + outside};
    o.pixel_m = (0.7 + 2 * outside) / 200;  // the image only seeds the fit
    const Summary s = locate(c.sensors, arrivals, o);
    const double zy = std::abs(s.y_m - c.y) / s.sigma_y_m, zz = std::abs(s.z_m - c.z) / s.sigma_z_m;
    covered += zy <= 2.0 && zz <= 2.0;
    z.push_back(zy);
    z.push_back(zz);
  }
  std::sort(z.begin(), z.end());
  return {static_cast<double>(covered) / cases, z[z.size() / 2], z.back()};
}

// Nominal: 0.954^2 = 0.91 for two independent axes at 2 sigma.
TEST(AutoSpeed, TwoSigmaCoversTheTruthWithFiveOrSixSensors) {
  const Coverage mild = coverage(0.25, 0.1e-6, 200, 2026);
  std::printf(
      "sources up to 0.25 m outside, 0.1 us: coverage %.3f, median |err|/sigma %.2f, worst "
      "%.1f\n",
      mild.both, mild.median_z, mild.worst_z);
  EXPECT_GE(mild.both, 0.90);
  EXPECT_LE(mild.both, 0.99);  // not bought with sigmas that are too large
  EXPECT_GT(mild.median_z, 0.45);
}

// Sources up to 0.6 m outside a 0.5 m array and 0.5 us pick noise: without the
// profile likelihood 0.895 of the cases were covered and the worst was 30 sigma off.
TEST(AutoSpeed, CurvedValleysBeyondTheArrayStayCovered) {
  const Coverage far = coverage(0.6, 0.5e-6, 200, 2026);
  std::printf(
      "sources up to 0.6 m outside, 0.5 us: coverage %.3f, median |err|/sigma %.2f, worst "
      "%.1f\n",
      far.both, far.median_z, far.worst_z);
  EXPECT_GE(far.both, 0.92);
  EXPECT_GT(far.median_z, 0.3);
}

}  // namespace
}  // namespace hvi::locate
