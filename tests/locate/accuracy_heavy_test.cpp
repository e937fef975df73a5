// Large Monte-Carlo study behind docs/locate.md: accuracy/cost table (pixel size
// and number of sensors vs error vs time, image alone and image + Ceres) and
// calibration over 2000 trials. Run: build/.../tests/locate_heavy_tests
#include <gtest/gtest.h>

#include <fmt/core.h>

#include "tests/locate/monte_carlo.hpp"

namespace hvi::locate {
namespace {

using namespace testing;

std::vector<Sensor> square8() {
  return {{"S1", -0.15, -0.15}, {"S2", 0.0, -0.15}, {"S3", 0.15, -0.15}, {"S4", 0.15, 0.0},
          {"S5", 0.15, 0.15},   {"S6", 0.0, 0.15},  {"S7", -0.15, 0.15}, {"S8", -0.15, 0.0}};
}

TEST(AccuracyHeavy, CostTable) {
  const double sigma = 0.2e-6;
  fmt::print(
      "| sensors | pixel (mm) | image: median / p95 (mm) | image + Ceres: median / p95 (mm) "
      "| image (ms) | Ceres (ms) |\n|---|---|---|---|---|---|\n");
  for (int layout = 0; layout < 2; ++layout)
    for (double pixel : {4e-3, 2e-3, 1e-3, 0.5e-3, 0.25e-3}) {
      const auto sensors = layout == 0 ? paper_sensors() : square8();
      Options opt;
      opt.speed_m_s = kSpeed;
      opt.pixel_m = pixel;
      const McResult r = monte_carlo(sensors, 0.025, 0.040, sigma, 100, 77, opt);
      fmt::print("| {} | {:.2f} | {:.3f} / {:.3f} | {:.3f} / {:.3f} | {:.2f} | {:.2f} |\n",
                 sensors.size(), pixel * 1e3, r.image_median_m * 1e3, r.image_p95_m * 1e3,
                 r.median_m * 1e3, r.p95_m * 1e3, r.image_ms, r.refine_ms);
      EXPECT_LT(r.median_m, 2e-3);
    }
}

TEST(AccuracyHeavy, Calibration2000Trials) {
  struct C {
    const char* name;
    std::vector<Sensor> s;
    double y, z;
  };
  const std::vector<C> cs = {{"paper, inside", paper_sensors(), 0.025, 0.040},
                             {"paper, outside", paper_sensors(), 0.120, 0.150},
                             {"square 8, inside", square8(), 0.025, 0.040},
                             {"square 8, outside", square8(), 0.25, 0.05}};
  fmt::print(
      "| layout | sigma_t (us) | median (mm) | p95 (mm) | |err_y| < 2 sigma_y | |err_z| < 2 "
      "sigma_z | 2-D 95 % ellipse |\n|---|---|---|---|---|---|---|\n");
  unsigned seed = 100;
  for (const auto& c : cs)
    for (double sigma : {0.05e-6, 0.2e-6, 1e-6}) {
      Options opt;
      opt.speed_m_s = kSpeed;
      opt.pixel_m = 2e-3;
      const McResult r = monte_carlo(c.s, c.y, c.z, sigma, 2000, seed++, opt);
      fmt::print("| {} | {:.2f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |\n", c.name,
                 sigma * 1e6, r.median_m * 1e3, r.p95_m * 1e3, r.cover_y, r.cover_z, r.cover_2d);
      // Binomial sd for 2000 trials: 0.5 %; +-2 % allows for linearisation at
      // 0.2 us. At 1 us with the spot outside the hull the linearised covariance
      // is known to under-cover (about 91 %, docs/locate.md): looser bound there.
      EXPECT_NEAR(r.cover_2d, 0.95, sigma > 0.5e-6 ? 0.06 : 0.02) << c.name << " " << sigma;
    }
}

}  // namespace
}  // namespace hvi::locate

namespace hvi::locate {
namespace {

// docs/measured.md: location error vs sensor count with the speed known and
// free: rings of 4-8 sensors (radius 0.15 m), sources inside (r = 0.05 m) and
// outside (r = 0.25 m), 0.1 us pick noise, 300 trials each.
TEST(AccuracyHeavy, SensorCountKnownAndFreeSpeed) {
  fmt::print(
      "| sensors | source | speed | median (mm) | p95 (mm) | 2-sigma coverage y / z | ms per "
      "location |\n|---|---|---|---|---|---|---|\n");
  unsigned seed = 500;
  for (int n : {4, 5, 6, 8})
    for (double r : {0.05, 0.25})
      for (bool known : {true, false}) {
        if (!known && n < 5) continue;  // 4 unknowns need 5 sensors to be over-determined
        Options opt;
        if (known) opt.speed_m_s = testing::kSpeed;
        opt.pixel_m = 1e-3;
        opt.region = Region{-0.35, 0.35, -0.35, 0.35};
        const McResult m = monte_carlo(testing::ring_sensors(n, 0.15), r * std::cos(0.7),
                                       r * std::sin(0.7), 0.1e-6, 300, seed++, opt);
        fmt::print("| {} | {} | {} | {:.3f} | {:.3f} | {:.3f} / {:.3f} | {:.1f} |\n", n,
                   r < 0.1 ? "inside" : "outside", known ? "known" : "free", m.median_m * 1e3,
                   m.p95_m * 1e3, m.cover_y, m.cover_z, m.image_ms + m.refine_ms);
        // A ring with the speed free has an exact twin of every source (its inverse
        // point at another speed): the locator reports both and widens the sigmas.
        const double floor = !known && r > 0.15 ? 0.8 : 0.9;
        EXPECT_GT(m.cover_y, floor);
        EXPECT_GT(m.cover_z, floor);
      }
}

}  // namespace
}  // namespace hvi::locate
