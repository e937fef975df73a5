// Noisy arrivals: error statistics and calibration of the reported sigmas
// (fast version; locate_heavy_tests has the large study and the cost table).
#include <gtest/gtest.h>

#include <fmt/core.h>

#include "tests/locate/monte_carlo.hpp"

namespace hvi::locate {
namespace {

using namespace testing;

struct Case {
  const char* name;
  std::vector<Sensor> sensors;
  double y, z;
  std::vector<double> sigmas;
};

std::vector<Case> cases() {
  // (name, layout, spot, noise levels); the full grid is in accuracy_heavy_test.cpp.
  return {{"paper fig. 11, spot inside the hull",
           paper_sensors(),
           0.025,
           0.040,
           {0.05e-6, 0.2e-6, 1e-6}},
          {"paper fig. 11, spot outside the hull", paper_sensors(), 0.120, 0.150, {0.2e-6}},
          {"ring of 8, spot outside the hull", ring_sensors(8, 0.08), 0.05, 0.12, {0.2e-6}}};
}

TEST(Accuracy, NoisyArrivalsErrorScalesWithNoiseAndSigmaIsCalibrated) {
  const int trials = 150;
  Options opt;
  opt.speed_m_s = kSpeed;
  opt.pixel_m = 2e-3;  // the refinement does not need a fine image
  unsigned seed = 1;
  for (const Case& c : cases())
    for (double sigma : c.sigmas) {
      const McResult r = monte_carlo(c.sensors, c.y, c.z, sigma, trials, seed++, opt);
      fmt::print(
          "{:40s} sigma {:4.2f} us: median {:6.3f} mm, p95 {:6.3f} mm, cover y {:.3f} z "
          "{:.3f} 2d {:.3f}\n",
          c.name, sigma * 1e6, r.median_m * 1e3, r.p95_m * 1e3, r.cover_y, r.cover_z, r.cover_2d);
      // Error of order v sigma (5.3 mm per us) times a geometry factor (about 1
      // inside the hull, 3-4 outside it).
      EXPECT_LT(r.median_m, 5.0 * kSpeed * sigma) << c.name;
      EXPECT_GT(r.median_m, 0.05 * kSpeed * sigma) << c.name;
      // Calibration: nominal 95.45 % (1-D) and 95 % (2-D); the binomial standard
      // deviation for 150 trials is 1.8 %, so +-5.5 % is a 3-sigma band.
      EXPECT_NEAR(r.cover_y, 0.9545, 0.055) << c.name << " " << sigma;
      EXPECT_NEAR(r.cover_z, 0.9545, 0.055) << c.name << " " << sigma;
      EXPECT_NEAR(r.cover_2d, 0.95, 0.055) << c.name << " " << sigma;
    }
}

}  // namespace
}  // namespace hvi::locate
