// Figures render and save; ticks follow 1-2-5 steps and decades.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/plot.hpp"

namespace {

TEST(Plot, TicksAreNice) {
  const auto t = hvi::plot::ticks({0.0, 1.0}, hvi::plot::Scale::linear, 5);
  ASSERT_GE(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);
  const auto d = hvi::plot::ticks({1e3, 2e6}, hvi::plot::Scale::log);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_DOUBLE_EQ(d.front(), 1e3);
  EXPECT_EQ(hvi::plot::tick_label(0.25, 0.05), "0.25");
}

TEST(Plot, FigureSavesPng) {
  using namespace hvi::plot;
  Figure fig({0, 10}, {-1, 1},
             {.title = "sine",
              .x_label = "time (us)",
              .y_label = "strain",
              .colour_bar = true,
              .colour_bar_label = "value"});
  cv::Mat values(50, 80, CV_64F);
  for (int r = 0; r < values.rows; ++r)
    for (int c = 0; c < values.cols; ++c) values.at<double>(r, c) = std::sin(0.1 * (r + c));
  fig.heat_map(values, {-1, 1}, cv::COLORMAP_VIRIDIS);
  std::vector<double> x, y;
  for (int i = 0; i <= 200; ++i) {
    x.push_back(i * 0.05);
    y.push_back(std::sin(x.back()));
  }
  fig.line(x, y, colour::red);
  fig.marker(5, 0, Marker::cross, colour::orange, 8, "peak");
  fig.ellipse(5, 0, 1, 0.2, 0.3, colour::white);
  fig.legend({{"sin(t)", colour::red}});
  const auto path = std::filesystem::temp_directory_path() / "hvi_plot_test.png";
  fig.save_png(path);
  const cv::Mat back = cv::imread(path.string());
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.cols, 1000);
  // Not a blank image: plenty of distinct colours.
  cv::Mat grey;
  cv::cvtColor(back, grey, cv::COLOR_BGR2GRAY);
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_LT(lo, 60);
  EXPECT_GT(hi, 200);
}

}  // namespace
