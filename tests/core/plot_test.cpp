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

namespace {

using namespace hvi::plot;

// Pixels that are not (nearly) white in a band of a picture.
int ink(const cv::Mat& picture, int from_col, int to_col, int from_row, int to_row) {
  int n = 0;
  for (int r = from_row; r < to_row; ++r)
    for (int c = from_col; c < to_col; ++c) {
      const auto p = picture.at<cv::Vec3b>(r, c);
      n += p[0] + p[1] + p[2] < 700;
    }
  return n;
}

TEST(Plot, WideTickLabelsWidenTheLeftMargin) {
  // "1.5e-10" beside a rotated y label: the margin grows instead of cutting it.
  const Figure narrow({0, 1}, {0, 1}, {.y_label = "strain"});
  const Figure wide({0, 1}, {0, 1.6e-10}, {.y_label = "strain"});
  EXPECT_GT(wide.plot_area().x, narrow.plot_area().x);
  EXPECT_GE(wide.plot_area().x, 52 + 60);  // the label "1.5e-10" is about 60 px at this size
}

TEST(Plot, MarkerLabelsFlipRatherThanLeaveTheCanvas) {
  Figure fig({0, 1}, {0, 1}, {});
  fig.marker(1.0, 0.5, Marker::triangle, colour::blue, 10, "a long sensor label");
  const cv::Mat picture = fig.render();
  // Beyond the marker (10 px into the 30-px right margin) there is no ink
  // beside the plot: the label went to the left instead of off the canvas.
  const cv::Rect area = fig.plot_area();
  EXPECT_EQ(ink(picture, picture.cols - 18, picture.cols, area.y, area.y + area.height), 0);
}

// A label moves off a place kept clear (a point drawn later) instead of covering it.
TEST(Plot, MarkerLabelsKeepOffPlacesKeptClear) {
  auto ink_at_the_kept_place = [](bool keep) {
    Figure fig({0, 1}, {0, 1}, {});
    const cv::Rect area = fig.plot_area();
    // Where the label goes first: up and to the right of the marker.
    const double kx = 0.4 + 40.0 / area.width, ky = 0.5 + 16.0 / area.height;
    if (keep) fig.keep_clear(kx, ky, 9);
    fig.marker(0.4, 0.5, Marker::circle, colour::blue, 9, "a label");
    const cv::Mat picture = fig.render();
    const cv::Point2d k = fig.to_pixel(kx, ky);
    const int x = static_cast<int>(k.x), y = static_cast<int>(k.y);
    return ink(picture, x - 9, x + 10, y - 9, y + 10);
  };
  const int covered = ink_at_the_kept_place(false), kept = ink_at_the_kept_place(true);
  EXPECT_GT(covered, 20) << "the label's first place is where the test expects it";
  EXPECT_LT(kept, covered - 20);
}

TEST(Plot, LegendBelowKeepsThePlotClear) {
  FigureOptions below;
  below.legend_below = true;
  Figure with_strip({0, 1}, {0, 1}, below);
  Figure inside({0, 1}, {0, 1}, {});
  for (Figure* f : {&with_strip, &inside}) f->legend({{"a fairly long legend entry", colour::red}});
  const cv::Mat a = with_strip.render(), b = inside.render();
  EXPECT_GT(a.rows, below.height);
  EXPECT_EQ(b.rows, FigureOptions{}.height);
  // Inside, the legend box covers the top right of the plot; below, that stays clear.
  const cv::Rect corner(with_strip.plot_area().x + with_strip.plot_area().width - 200,
                        with_strip.plot_area().y + 4, 190, 30);
  cv::Mat ga, gb;
  cv::cvtColor(a(corner), ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b(corner), gb, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(gb < 100), cv::countNonZero(ga < 100) + 50);
}

TEST(Plot, SideBySidePadsToOneHeight) {
  const cv::Mat a(100, 40, CV_8UC3, colour::black), b(60, 30, CV_8UC3, colour::black);
  const cv::Mat both = side_by_side({a, b});
  EXPECT_EQ(both.rows, 100);
  EXPECT_EQ(both.cols, 70);
  EXPECT_EQ(both.at<cv::Vec3b>(90, 50), cv::Vec3b(255, 255, 255));
}

}  // namespace
