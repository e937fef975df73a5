#pragma once
// Figures for people: axes with ticks and labels, line plots, heat maps with a
// colour bar, markers, ellipses and legends, drawn with OpenCV and saved as PNG
// (atomically). Data coordinates go in; pixel mapping, tick choice ("nice"
// 1-2-5 steps, decades on log axes) and layout are handled here so every image
// of the toolkit reads the same way.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace hvi::plot {

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

enum class Scale { linear, log };

struct FigureOptions {
  int width = 1000;
  int height = 640;
  std::string title;
  std::string subtitle;  // a second, smaller line under the title (a caption)
  std::string x_label;
  std::string y_label;
  Scale x_scale = Scale::linear;
  Scale y_scale = Scale::linear;
  bool equal_aspect = false;  // one data unit is as long on x as on y (maps)
  bool colour_bar = false;    // reserve room on the right for a colour bar
  std::string colour_bar_label;
  // The legend goes in a strip below the figure instead of over the data, so it
  // never hides a sensor or a curve (maps); line plots keep it inside.
  bool legend_below = false;
  bool y_ticks = true;  // false: no y tick labels (stacked traces label themselves)
};

// BGR colours that stay distinct on white and on the viridis/inferno maps.
namespace colour {
inline const cv::Scalar black{0, 0, 0};
inline const cv::Scalar white{255, 255, 255};
inline const cv::Scalar blue{180, 90, 20};
inline const cv::Scalar orange{14, 127, 255};
inline const cv::Scalar green{44, 160, 44};
inline const cv::Scalar red{40, 39, 214};
inline const cv::Scalar purple{189, 103, 148};
inline const cv::Scalar grey{127, 127, 127};
inline const cv::Scalar cyan{207, 190, 23};
}  // namespace colour

enum class Marker { circle, cross, triangle, square, star };

class Figure {
 public:
  Figure(Range x, Range y, FigureOptions options);

  // Polyline through the points; non-finite points break the line.
  void line(std::span<const double> x, std::span<const double> y, const cv::Scalar& bgr,
            int thickness = 2, bool dashed = false);
  // values: rows run from y.hi (row 0) down to y.lo, columns from x.lo to x.hi.
  // mask (optional, CV_8U, same size): 0 marks pixels drawn dimmed (e.g. cone of influence).
  void heat_map(const cv::Mat& values, Range colour_range, int colormap,
                const cv::Mat& mask = cv::Mat());
  // The same over the data rectangle [x.lo, x.hi] x [y.lo, y.hi] only (an image
  // smaller than the figure's range); what falls outside the axes is cut.
  void heat_map(const cv::Mat& values, Range colour_range, int colormap, Range x, Range y);
  // The label is outlined (legible on white and on dark maps) and flips to the
  // other side of the marker rather than leave the canvas, or cover a marker or
  // label drawn before it (draw the markers first to keep labels off them all).
  void marker(double x, double y, Marker shape, const cv::Scalar& bgr, int size = 9,
              const std::string& label = {});
  // A marker's place (size as in marker) that later labels keep off.
  void keep_clear(double x, double y, int size);
  // Ellipse with semi-axes a (along angle_rad from +x) and b, in data units;
  // solid on a white halo, or dashed without one (a second level inside a first).
  void ellipse(double cx, double cy, double a, double b, double angle_rad, const cv::Scalar& bgr,
               int thickness = 2, bool dashed = false);
  void text(double x, double y, const std::string& label, const cv::Scalar& bgr,
            double scale = 0.5);
  struct LegendEntry {
    std::string name;
    cv::Scalar bgr;
    bool dashed = false;
    std::optional<Marker> marker;  // a marker instead of a line swatch
  };
  void legend(const std::vector<LegendEntry>& entries);
  // A scale bar of the given length in data units with its label, bottom left.
  void scale_bar(double length, const std::string& label);

  // The finished picture: frame, ticks, labels and the legend strip (once).
  cv::Mat render();
  void save_png(const std::filesystem::path& path);
  const cv::Mat& canvas() const { return canvas_; }
  const cv::Rect& plot_area() const { return area_; }
  cv::Point2d to_pixel(double x, double y) const;
  bool inside(double x, double y) const;

 private:
  void keep_clear(cv::Point centre, int size);  // in pixels
  void draw_frame();
  void draw_colour_bar();
  cv::Mat legend_strip(int width) const;
  double map_x(double x) const;
  double map_y(double y) const;

  Range x_, y_;
  FigureOptions options_;
  cv::Mat canvas_;
  cv::Rect area_;
  cv::Rect bar_;
  Range colour_range_{};
  int colormap_ = -1;
  bool frame_drawn_ = false;
  std::vector<LegendEntry> legend_entries_;  // legend_below: drawn by render()
  std::vector<cv::Rect> taken_;              // markers and their labels, in pixels
};

// Pictures side by side (same height: shorter ones are padded with white).
cv::Mat side_by_side(const std::vector<cv::Mat>& pictures);
void save_png(const std::filesystem::path& path, const cv::Mat& picture);

// "Nice" tick values covering [lo, hi] (1-2-5 steps; decades on log scale).
std::vector<double> ticks(Range range, Scale scale, int target_count = 6);
std::string tick_label(double value, double step);

}  // namespace hvi::plot
