// Delay-and-sum image (Eq. 19): kernel accuracy, agreement with a plain double
// reference, peak position, fusion modes, peak finding, grid validation.
#include "locate/delay_and_sum.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "tests/locate/test_support.hpp"

namespace hvi::locate {
namespace {

using namespace testing;

TEST(FastExp2, RelativeErrorBelowStatedBound) {
  double worst = 0.0;
  for (int k = 0; k <= 1'000'000; ++k) {
    const float x = static_cast<float>(-126.0 * k / 1'000'000.0);
    const double exact = std::exp2(static_cast<double>(x));
    worst = std::max(worst, std::abs(fast_exp2(x) - exact) / exact);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(fast_exp2(0.0f), 1.0f);
  EXPECT_LE(fast_exp2(-1000.0f), 1.2e-38f);
  EXPECT_GE(fast_exp2(-1000.0f), 0.0f);
}

// The image from the formula of the header, in double, pixel by pixel.
double reference_pixel(const std::vector<Observation>& obs, double y, double z, double v, double h,
                       Fusion fusion) {
  double sum = 0.0, logp = 0.0;
  int pairs = 0;
  for (std::size_t i = 0; i < obs.size(); ++i)
    for (std::size_t j = i + 1; j < obs.size(); ++j) {
      const double dd = std::hypot(y - obs[i].y_m, z - obs[i].z_m) -
                        std::hypot(y - obs[j].y_m, z - obs[j].z_m) -
                        v * (obs[i].arrival_s - obs[j].arrival_s);
      const double w2 =
          v * v * (obs[i].sigma_s * obs[i].sigma_s + obs[j].sigma_s * obs[j].sigma_s) + h * h / 3.0;
      sum += std::exp(-dd * dd / (2 * w2));
      logp += -dd * dd / (2 * w2);
      ++pairs;
    }
  return fusion == Fusion::sum ? sum / pairs : logp;
}

TEST(DelayAndSum, MatchesDoubleReference) {
  const auto sensors = ring_sensors(6, 0.12);
  const auto obs = to_observations(sensors, exact_arrivals(sensors, 0.02, 0.03), 0.3e-6);
  const Grid g = make_grid({-0.15, 0.15, -0.1, 0.12}, 1e-3);
  const DistanceMaps maps(g, obs);
  ImageOptions io;
  io.speed_m_s = kSpeed;
  const Image img = delay_and_sum(maps, obs, io);
  ASSERT_EQ(img.values.size(), g.size());
  double worst = 0.0;
  for (int iz = 0; iz < g.nz; iz += 7)
    for (int iy = 0; iy < g.ny; iy += 5)
      worst =
          std::max(worst, std::abs(img.at(iy, iz) - reference_pixel(obs, g.y(iy), g.z(iz), kSpeed,
                                                                    1e-3, Fusion::sum)));
  // float distances (~1e-8 m over 0.3 m) and the 1e-6 exp: 1e-5 absolute is ample.
  EXPECT_LT(worst, 1e-5);

  // Product fusion: log image differs from the reference by a constant (the max).
  io.fusion = Fusion::product;
  const Image prod = delay_and_sum(maps, obs, io);
  double ref_max = -1e300;
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy)
      ref_max =
          std::max(ref_max, reference_pixel(obs, g.y(iy), g.z(iz), kSpeed, 1e-3, Fusion::product));
  double worst_p = 0.0;
  for (int iz = 0; iz < g.nz; iz += 7)
    for (int iy = 0; iy < g.ny; iy += 5) {
      const double ref =
          std::exp(reference_pixel(obs, g.y(iy), g.z(iz), kSpeed, 1e-3, Fusion::product) - ref_max);
      worst_p = std::max(worst_p, std::abs(prod.at(iy, iz) - ref));
    }
  EXPECT_LT(worst_p, 1e-4);
}

TEST(DelayAndSum, PeakWithinOnePixelOfTheSourceForBothFusions) {
  const auto sensors = paper_sensors();
  const double ys = 0.021, zs = 0.047;
  const auto obs = to_observations(sensors, exact_arrivals(sensors, ys, zs), 0.05e-6);
  const double h = 0.5e-3;
  const Grid g = make_grid({-0.18, 0.24, -0.04, 0.19}, h);
  const DistanceMaps maps(g, obs);
  for (Fusion f : {Fusion::sum, Fusion::product}) {
    ImageOptions io;
    io.speed_m_s = kSpeed;
    io.fusion = f;
    const Image img = delay_and_sum(maps, obs, io);
    const auto peaks = find_peaks(img, 3, 5e-3);
    ASSERT_FALSE(peaks.empty());
    EXPECT_LE(std::abs(peaks[0].y_m - ys), h) << static_cast<int>(f);
    EXPECT_LE(std::abs(peaks[0].z_m - zs), h) << static_cast<int>(f);
    // Sum: the peak pixel centre is up to h/2 off the crossing, which costs
    // each pair up to exp(-(2 * 0.35 h)^2 / (2 w^2)); product: normalised to 1.
    if (f == Fusion::sum) {
      EXPECT_GT(peaks[0].value, 0.6);
    } else {
      EXPECT_FLOAT_EQ(peaks[0].value, 1.0f);
    }
  }
}

TEST(DelayAndSum, ThreadCountDoesNotChangeTheImage) {
  const auto sensors = ring_sensors(8, 0.1);
  const auto obs = to_observations(sensors, exact_arrivals(sensors, -0.01, 0.02), 0.2e-6);
  const Grid g = make_grid({-0.12, 0.12, -0.12, 0.12}, 1e-3);
  const DistanceMaps maps(g, obs);
  ImageOptions io;
  io.threads = 1;
  const Image a = delay_and_sum(maps, obs, io);
  io.threads = 2;
  const Image b = delay_and_sum(maps, obs, io);
  EXPECT_EQ(a.values, b.values);
}

TEST(FindPeaks, OrderSeparationAndPlateaus) {
  Image img;
  img.grid = make_grid({0.0, 0.05, 0.0, 0.05}, 1e-3);
  img.values.assign(img.grid.size(), 0.0f);
  auto blob = [&](double y, double z, double a) {
    for (int iz = 0; iz < img.grid.nz; ++iz)
      for (int iy = 0; iy < img.grid.ny; ++iy) {
        const double r2 = std::pow(img.grid.y(iy) - y, 2) + std::pow(img.grid.z(iz) - z, 2);
        img.values[static_cast<std::size_t>(iz * img.grid.ny + iy)] +=
            static_cast<float>(a * std::exp(-r2 / (2 * 2e-3 * 2e-3)));
      }
  };
  blob(0.0105, 0.0105, 1.0);
  blob(0.0405, 0.0305, 0.6);
  blob(0.0125, 0.0105, 0.0);  // nothing
  const auto peaks = find_peaks(img, 5, 5e-3, 0.2);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].y_m, 0.0105, 1e-9);
  EXPECT_NEAR(peaks[1].z_m, 0.0305, 1e-9);
  // A flat image is one plateau: one peak.
  std::fill(img.values.begin(), img.values.end(), 0.5f);
  EXPECT_EQ(find_peaks(img, 5, 0.0, 0.2).size(), 1u);
}

TEST(Grid, ValidatesRegionAndPixel) {
  EXPECT_THROW(make_grid({0.1, 0.0, 0.0, 0.1}, 1e-3), InputError);
  EXPECT_THROW(make_grid({0.0, 0.1, 0.0, 0.1}, 0.0), InputError);
  EXPECT_THROW(make_grid({0.0, 0.1, 0.0, 0.1}, -1e-3), InputError);
  EXPECT_THROW(make_grid({0.0, 0.1, 0.0, 0.1}, NAN), InputError);
  EXPECT_THROW(make_grid({0.0, 1.0, 0.0, 1.0}, 1e-5), InputError);  // 1e10 pixels
  const Grid g = make_grid({-0.1, 0.1, -0.05, 0.05}, 1e-3);
  EXPECT_EQ(g.ny, 200);
  EXPECT_EQ(g.nz, 100);
  EXPECT_NEAR(g.y(0), -0.0995, 1e-12);
  EXPECT_NEAR(g.z(g.nz - 1), 0.0495, 1e-12);
}

TEST(Region, DefaultIsTheBoundingBoxPlusTwentyPercent) {
  const auto obs = to_observations(paper_sensors(), exact_arrivals(paper_sensors(), 0, 0), 1e-7);
  const Region r = default_region(obs);
  EXPECT_NEAR(r.y_min_m, -0.127 - 0.2 * 0.307, 1e-12);
  EXPECT_NEAR(r.y_max_m, 0.180 + 0.2 * 0.307, 1e-12);
  EXPECT_NEAR(r.z_min_m, -0.2 * 0.153501, 1e-4);  // z extent 0.15 < half of 0.307
  EXPECT_NEAR(r.z_max_m, 0.150 + 0.2 * 0.1535, 1e-12);
}

}  // namespace
}  // namespace hvi::locate
