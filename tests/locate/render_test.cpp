// The location figure: a map that holds every sensor and a zoom beside it.
#include "locate/render.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "locate/locator.hpp"
#include "tests/locate/test_support.hpp"

namespace hvi::locate {
namespace {

using namespace testing;

Summary located_with_far_sensor(std::vector<Sensor>& sensors) {
  sensors = paper_sensors();
  // A fifth sensor far outside the default region, with a wild arrival: rejected.
  sensors.push_back({"far", 0.9, -0.6});
  auto arrivals = exact_arrivals(sensors, 0.02, 0.03);
  arrivals.back().arrival_s = *arrivals.back().arrival_s + 80e-6;
  Options o;
  o.speed_m_s = kSpeed;
  o.region = Region{-0.2, 0.2, -0.2, 0.2};
  return locate(sensors, arrivals, o);
}

TEST(Render, MapGrowsToHoldEverySensor) {
  std::vector<Sensor> sensors;
  const Summary s = located_with_far_sensor(sensors);
  const Grid& g = s.image.grid;
  ASSERT_LT(g.y0_m + g.ny * g.pixel_m, 0.9) << "the sensor is outside the image";
  const MapExtent e = map_extent(s, sensors);
  for (const Sensor& sn : sensors) {
    EXPECT_LT(e.y_lo_m, sn.y_m) << sn.id;
    EXPECT_GT(e.y_hi_m, sn.y_m) << sn.id;
    EXPECT_LT(e.z_lo_m, sn.z_m) << sn.id;
    EXPECT_GT(e.z_hi_m, sn.z_m) << sn.id;
  }
  // The image's own region is kept.
  EXPECT_LE(e.y_lo_m, g.y0_m);
  EXPECT_LE(e.z_lo_m, g.z0_m);
}

TEST(Render, ImageHasAMapAndAZoomPanel) {
  std::vector<Sensor> sensors;
  const Summary s = located_with_far_sensor(sensors);
  const auto path = std::filesystem::temp_directory_path() / "hvi_render_test.png";
  RenderOptions ro;
  ro.true_y_m = 0.02;
  ro.true_z_m = 0.03;
  render_png(path, s, sensors, ro);
  const cv::Mat png = cv::imread(path.string());
  std::filesystem::remove(path);
  ASSERT_FALSE(png.empty());
  EXPECT_GT(png.cols, ro.width_px + 300) << "map plus zoom panel";
}

}  // namespace
}  // namespace hvi::locate
