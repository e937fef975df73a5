#include "core/plot.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace hvi::plot {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kMarginLeft = 95;  // at least; wider when tick labels need it
constexpr double kTickScale = 0.45;
constexpr int kMarginRight = 30;
constexpr int kMarginTop = 50;
constexpr int kMarginBottom = 70;
constexpr int kColourBarRoom = 120;

double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return nice * mag;
}

void put_text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& bgr,
              int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, bgr, thickness, cv::LINE_AA);
}

cv::Size text_size(const std::string& s, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &baseline);
}

// Text rotated by 90 degrees (reading bottom to top), centred on `centre`.
void put_vertical_text(cv::Mat& img, const std::string& s, cv::Point centre, double scale) {
  const cv::Size size = text_size(s, scale);
  cv::Mat tile(size.height + 8, size.width + 4, CV_8UC3, colour::white);
  put_text(tile, s, {2, size.height + 2}, scale, colour::black);
  cv::Mat rotated;
  cv::rotate(tile, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(centre.x - rotated.cols / 2, centre.y - rotated.rows / 2, rotated.cols,
               rotated.rows);
  dst &= cv::Rect(0, 0, img.cols, img.rows);
  if (dst.area() > 0) rotated(cv::Rect(0, 0, dst.width, dst.height)).copyTo(img(dst));
}

double to_axis(double v, Scale s) {
  return s == Scale::log ? std::log10(v) : v;
}

std::vector<std::pair<double, std::string>> tick_labels(Range r, Scale s) {
  const auto t = ticks(r, s);
  const double step = t.size() > 1 ? std::abs(t[1] - t[0]) : 1.0;
  std::vector<std::pair<double, std::string>> out;
  for (double v : t)
    out.emplace_back(v, s == Scale::log ? fmt::format("{:g}", v) : tick_label(v, step));
  return out;
}

// White text with a dark outline: legible on white paper and on a dark map alike.
void put_outlined(cv::Mat& img, const std::string& s, cv::Point at, double scale,
                  const cv::Scalar& fill = colour::white) {
  put_text(img, s, at, scale, {40, 40, 40}, 4);
  put_text(img, s, at, scale, fill, 1);
}

}  // namespace

std::vector<double> ticks(Range range, Scale scale, int target_count) {
  std::vector<double> out;
  const double lo = std::min(range.lo, range.hi);
  const double hi = std::max(range.lo, range.hi);
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  if (scale == Scale::log) {
    if (lo <= 0.0) return {};
    const int d0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
    const int d1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
    for (int d = d0; d <= d1; ++d) out.push_back(std::pow(10.0, d));
    if (out.size() < 3) {  // short log axis: add 2x and 5x
      std::vector<double> more;
      for (int d = d0 - 1; d <= d1; ++d)
        for (double m : {1.0, 2.0, 5.0}) {
          const double v = m * std::pow(10.0, d);
          if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) more.push_back(v);
        }
      out = more;
    }
    return out;
  }
  const double step = nice_step(hi - lo, target_count);
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
    out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return out;
}

std::string tick_label(double value, double step) {
  if (value == 0.0) return "0";
  const double a = std::abs(value);
  if (a >= 1e5 || a < 1e-3) return fmt::format("{:.3g}", value);
  const int decimals =
      step > 0 ? std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9))) : 2;
  return fmt::format("{:.{}f}", value, std::min(decimals, 6));
}

Figure::Figure(Range x, Range y, FigureOptions options)
    : x_(x), y_(y), options_(std::move(options)) {
  if (!(x_.hi > x_.lo)) x_.hi = x_.lo + 1.0;
  if (!(y_.hi > y_.lo)) y_.hi = y_.lo + 1.0;
  if (options_.x_scale == Scale::log && x_.lo <= 0)
    throw InputError("plot", "log x axis needs x > 0");
  if (options_.y_scale == Scale::log && y_.lo <= 0)
    throw InputError("plot", "log y axis needs y > 0");
  canvas_ = cv::Mat(options_.height, options_.width, CV_8UC3, colour::white);
  const int right = kMarginRight + (options_.colour_bar ? kColourBarRoom : 0);
  // Room for the widest y tick label and the rotated y label beside it, so
  // "1.5e-10" is never cut by the axis title.
  int widest = 0;
  if (options_.y_ticks)
    for (const auto& [v, label] : tick_labels(y_, options_.y_scale))
      widest = std::max(widest, text_size(label, kTickScale).width);
  const int left = std::max(kMarginLeft, widest + 10 + 42);
  const int top = kMarginTop + (options_.subtitle.empty() ? 0 : 22);
  area_ = cv::Rect(left, top, options_.width - left - right, options_.height - top - kMarginBottom);
  if (options_.equal_aspect) {
    const double sx = area_.width / (x_.hi - x_.lo);
    const double sy = area_.height / (y_.hi - y_.lo);
    const double s = std::min(sx, sy);
    const int w = static_cast<int>(std::lround(s * (x_.hi - x_.lo)));
    const int h = static_cast<int>(std::lround(s * (y_.hi - y_.lo)));
    area_ = cv::Rect(area_.x + (area_.width - w) / 2, area_.y + (area_.height - h) / 2, w, h);
  }
  if (options_.colour_bar) bar_ = cv::Rect(area_.x + area_.width + 25, area_.y, 22, area_.height);
  // Light grid first, so data drawn later lies on top of it.
  for (double t : ticks(x_, options_.x_scale)) {
    const int px = static_cast<int>(std::lround(map_x(t)));
    cv::line(canvas_, {px, area_.y}, {px, area_.y + area_.height}, {230, 230, 230}, 1);
  }
  for (double t : ticks(y_, options_.y_scale)) {
    const int py = static_cast<int>(std::lround(map_y(t)));
    cv::line(canvas_, {area_.x, py}, {area_.x + area_.width, py}, {230, 230, 230}, 1);
  }
}

double Figure::map_x(double x) const {
  const double a = to_axis(x, options_.x_scale), lo = to_axis(x_.lo, options_.x_scale),
               hi = to_axis(x_.hi, options_.x_scale);
  return area_.x + (a - lo) / (hi - lo) * area_.width;
}

double Figure::map_y(double y) const {
  const double a = to_axis(y, options_.y_scale), lo = to_axis(y_.lo, options_.y_scale),
               hi = to_axis(y_.hi, options_.y_scale);
  return area_.y + area_.height - (a - lo) / (hi - lo) * area_.height;
}

cv::Point2d Figure::to_pixel(double x, double y) const {
  return {map_x(x), map_y(y)};
}

bool Figure::inside(double x, double y) const {
  return x >= x_.lo && x <= x_.hi && y >= y_.lo && y <= y_.hi;
}

void Figure::line(std::span<const double> x, std::span<const double> y, const cv::Scalar& bgr,
                  int thickness, bool dashed) {
  cv::Mat plot_area = canvas_(area_);
  const cv::Point2d offset(area_.x, area_.y);
  constexpr int kShift = 4;  // sub-pixel precision for smooth curves
  auto fixed = [&](cv::Point2d p) {
    return cv::Point(static_cast<int>(std::lround((p.x - offset.x) * (1 << kShift))),
                     static_cast<int>(std::lround((p.y - offset.y) * (1 << kShift))));
  };
  const std::size_t n = std::min(x.size(), y.size());
  bool have_prev = false;
  cv::Point2d prev;
  double dash_phase = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = std::isfinite(x[i]) && std::isfinite(y[i]) &&
                    (options_.x_scale != Scale::log || x[i] > 0) &&
                    (options_.y_scale != Scale::log || y[i] > 0);
    if (!ok) {
      have_prev = false;
      continue;
    }
    const cv::Point2d p = to_pixel(x[i], y[i]);
    if (have_prev && !dashed) {
      cv::line(plot_area, fixed(prev), fixed(p), bgr, thickness, cv::LINE_AA, kShift);
    } else if (have_prev) {
      // 10 px on, 6 px off along the curve, also across one long segment.
      const double len = cv::norm(p - prev);
      const int pieces = std::max(1, static_cast<int>(std::ceil(len / 2.0)));
      for (int k = 0; k < pieces; ++k) {
        const cv::Point2d a = prev + (p - prev) * (static_cast<double>(k) / pieces);
        const cv::Point2d b = prev + (p - prev) * (static_cast<double>(k + 1) / pieces);
        if (std::fmod(dash_phase, 16.0) < 10.0)
          cv::line(plot_area, fixed(a), fixed(b), bgr, thickness, cv::LINE_AA, kShift);
        dash_phase += len / pieces;
      }
    }
    prev = p;
    have_prev = true;
  }
}

void Figure::heat_map(const cv::Mat& values, Range colour_range, int colormap,
                      const cv::Mat& mask) {
  CV_Assert(values.type() == CV_64F && !values.empty());
  colour_range_ = colour_range;
  colormap_ = colormap;
  const double span = colour_range.hi > colour_range.lo ? colour_range.hi - colour_range.lo : 1.0;
  cv::Mat scaled;
  values.convertTo(scaled, CV_8U, 255.0 / span, -255.0 * colour_range.lo / span);
  cv::Mat rgb;
  cv::applyColorMap(scaled, rgb, colormap);
  if (!mask.empty()) {
    CV_Assert(mask.size() == values.size() && mask.type() == CV_8U);
    cv::Mat dim;
    cv::addWeighted(rgb, 0.45, cv::Mat(rgb.size(), rgb.type(), colour::white), 0.55, 0.0, dim);
    dim.copyTo(rgb, mask == 0);
  }
  cv::Mat resized;
  cv::resize(rgb, resized, area_.size(), 0, 0,
             values.cols < area_.width / 2 || values.rows < area_.height / 2 ? cv::INTER_NEAREST
                                                                             : cv::INTER_AREA);
  resized.copyTo(canvas_(area_));
}

void Figure::heat_map(const cv::Mat& values, Range colour_range, int colormap, Range x, Range y) {
  CV_Assert(values.type() == CV_64F && !values.empty());
  colour_range_ = colour_range;
  colormap_ = colormap;
  const double span = colour_range.hi > colour_range.lo ? colour_range.hi - colour_range.lo : 1.0;
  cv::Mat scaled, rgb;
  values.convertTo(scaled, CV_8U, 255.0 / span, -255.0 * colour_range.lo / span);
  cv::applyColorMap(scaled, rgb, colormap);
  const cv::Point2d a = to_pixel(x.lo, y.hi), b = to_pixel(x.hi, y.lo);
  const cv::Rect target(
      cv::Point(static_cast<int>(std::lround(a.x)), static_cast<int>(std::lround(a.y))),
      cv::Point(static_cast<int>(std::lround(b.x)), static_cast<int>(std::lround(b.y))));
  if (target.width <= 0 || target.height <= 0) return;
  cv::Mat resized;
  cv::resize(rgb, resized, target.size(), 0, 0,
             values.cols < target.width / 2 ? cv::INTER_NEAREST : cv::INTER_AREA);
  const cv::Rect shown = target & area_;
  if (shown.area() <= 0) return;
  resized(shown - target.tl()).copyTo(canvas_(shown));
}

namespace {
// A marker centred on c; light fills get a dark edge so they show on white too.
void draw_marker(cv::Mat& canvas_, cv::Point c, Marker shape, const cv::Scalar& bgr, int size) {
  const int s = size;
  switch (shape) {
    case Marker::circle:
      cv::circle(canvas_, c, s, colour::white, 4, cv::LINE_AA);
      cv::circle(canvas_, c, s, bgr, 2, cv::LINE_AA);
      break;
    case Marker::cross:
      for (int pass = 0; pass < 2; ++pass) {
        const cv::Scalar col = pass == 0 ? colour::white : bgr;
        const int th = pass == 0 ? 5 : 2;
        cv::line(canvas_, c + cv::Point(-s, -s), c + cv::Point(s, s), col, th, cv::LINE_AA);
        cv::line(canvas_, c + cv::Point(-s, s), c + cv::Point(s, -s), col, th, cv::LINE_AA);
      }
      break;
    case Marker::triangle: {
      std::vector<cv::Point> tri{c + cv::Point(0, -s), c + cv::Point(s, s), c + cv::Point(-s, s)};
      cv::fillConvexPoly(canvas_, tri, bgr, cv::LINE_AA);
      cv::polylines(canvas_, tri, true,
                    bgr[0] + bgr[1] + bgr[2] > 600 ? cv::Scalar(40, 40, 40) : colour::white, 1,
                    cv::LINE_AA);
      break;
    }
    case Marker::square:
      cv::rectangle(canvas_, c - cv::Point(s, s), c + cv::Point(s, s), bgr, cv::FILLED);
      cv::rectangle(canvas_, c - cv::Point(s, s), c + cv::Point(s, s), colour::white, 1);
      break;
    case Marker::star:
      for (int k = 0; k < 4; ++k) {
        const double a = k * CV_PI / 4;
        const cv::Point d(static_cast<int>(s * std::cos(a)), static_cast<int>(s * std::sin(a)));
        cv::line(canvas_, c - d, c + d, colour::white, 5, cv::LINE_AA);
        cv::line(canvas_, c - d, c + d, bgr, 2, cv::LINE_AA);
      }
      break;
  }
}
}  // namespace

void Figure::marker(double x, double y, Marker shape, const cv::Scalar& bgr, int size,
                    const std::string& label) {
  const cv::Point2d p = to_pixel(x, y);
  const cv::Point c(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  draw_marker(canvas_, c, shape, bgr, size);
  const int s = size;
  keep_clear(c, size);
  if (!label.empty()) {
    // Up and to the right of the marker; to the left or below where that would
    // leave the canvas. Of those, the first that covers no marker or label drawn
    // before it (the first if every one does).
    const cv::Size sz = text_size(label, 0.5, 2);
    auto place = [&](cv::Point at) {
      if (at.x + sz.width > canvas_.cols - 4) at.x = c.x - s - 4 - sz.width;
      if (at.y - sz.height < 4) at.y = c.y + s + 4 + sz.height;
      at.x = std::max(at.x, 4);
      at.y = std::min(at.y, canvas_.rows - 4);
      return at;
    };
    auto box = [&](cv::Point at) {
      return cv::Rect(at.x, at.y - sz.height, sz.width, sz.height + 4);
    };
    const cv::Point tries[] = {c + cv::Point(s + 4, -s - 2),
                               c + cv::Point(s + 4, s + 4 + sz.height),
                               cv::Point(c.x - s - 4 - sz.width, c.y - s - 2),
                               cv::Point(c.x - s - 4 - sz.width, c.y + s + 4 + sz.height)};
    cv::Point at = place(tries[0]);
    for (const cv::Point& t : tries) {
      const cv::Point spot = place(t);
      const cv::Rect b = box(spot);
      if (std::none_of(taken_.begin(), taken_.end(),
                       [&](const cv::Rect& r) { return (r & b).area() > 0; })) {
        at = spot;
        break;
      }
    }
    taken_.push_back(box(at));
    // Light colours get a dark outline, dark ones a white one: both read on
    // white paper and on a dark map.
    if (bgr[0] + bgr[1] + bgr[2] > 600) {
      put_outlined(canvas_, label, at, 0.5, bgr);
    } else {
      put_text(canvas_, label, at, 0.5, colour::white, 4);
      put_text(canvas_, label, at, 0.5, bgr, 1);
    }
  }
}

void Figure::keep_clear(double x, double y, int size) {
  const cv::Point2d p = to_pixel(x, y);
  keep_clear(cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))),
             size);
}

void Figure::keep_clear(cv::Point centre, int size) {
  taken_.emplace_back(centre.x - size, centre.y - size, 2 * size + 1, 2 * size + 1);
}

void Figure::ellipse(double cx, double cy, double a, double b, double angle_rad,
                     const cv::Scalar& bgr, int thickness, bool dashed) {
  std::vector<double> xs, ys;
  for (int k = 0; k <= 120; ++k) {
    const double t = 2.0 * CV_PI * k / 120.0;
    const double u = a * std::cos(t), v = b * std::sin(t);
    xs.push_back(cx + u * std::cos(angle_rad) - v * std::sin(angle_rad));
    ys.push_back(cy + u * std::sin(angle_rad) + v * std::cos(angle_rad));
  }
  if (!dashed) line(xs, ys, colour::white, thickness + 2);
  line(xs, ys, bgr, thickness, dashed);
}

void Figure::text(double x, double y, const std::string& label, const cv::Scalar& bgr,
                  double scale) {
  const cv::Point2d p = to_pixel(x, y);
  const cv::Point at(static_cast<int>(p.x), static_cast<int>(p.y));
  put_text(canvas_, label, at, scale, colour::white, 4);
  put_text(canvas_, label, at, scale, bgr, 1);
}

namespace {
void legend_swatch(cv::Mat& img, cv::Point from, const Figure::LegendEntry& e) {
  if (e.marker) {
    draw_marker(img, from + cv::Point(14, 0), *e.marker, e.bgr, 7);
    return;
  }
  // A light colour gets a dark edge, or it would vanish on the white strip.
  const bool light = e.bgr[0] + e.bgr[1] + e.bgr[2] > 600;
  if (light) cv::line(img, from, from + cv::Point(28, 0), {60, 60, 60}, 5, cv::LINE_AA);
  for (int x = 0; x < 28; x += e.dashed ? 10 : 28) {
    const cv::Point a = from + cv::Point(x, 0), b = from + cv::Point(e.dashed ? x + 6 : 28, 0);
    cv::line(img, a, b, e.bgr, 3, cv::LINE_AA);
  }
}
}  // namespace

cv::Mat Figure::legend_strip(int width) const {
  // Entries flow left to right and wrap; each one is a swatch and its name.
  const int row = 24, pad = 12;
  std::vector<std::pair<cv::Point, std::size_t>> places;
  int x = pad, y = 0;
  for (std::size_t i = 0; i < legend_entries_.size(); ++i) {
    const int w = 36 + text_size(legend_entries_[i].name, 0.5).width + 24;
    if (x + w > width - pad && x > pad) x = pad, y += row;
    places.push_back({{x, y}, i});
    x += w;
  }
  cv::Mat strip(y + row + 10, width, CV_8UC3, colour::white);
  for (const auto& [at, i] : places) {
    const int yy = at.y + row / 2 + 2;
    legend_swatch(strip, {at.x, yy}, legend_entries_[i]);
    put_text(strip, legend_entries_[i].name, {at.x + 36, yy + 5}, 0.5, colour::black);
  }
  return strip;
}

void Figure::legend(const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  if (options_.legend_below) {
    legend_entries_.insert(legend_entries_.end(), entries.begin(), entries.end());
    return;
  }
  int width = 0;
  for (const auto& e : entries) width = std::max(width, text_size(e.name, 0.5).width);
  const int row = 22;
  const cv::Rect box(area_.x + area_.width - width - 60, area_.y + 8, width + 52,
                     row * static_cast<int>(entries.size()) + 8);
  cv::Mat roi = canvas_(box & cv::Rect(0, 0, canvas_.cols, canvas_.rows));
  cv::addWeighted(roi, 0.25, cv::Mat(roi.size(), roi.type(), colour::white), 0.75, 0.0, roi);
  cv::rectangle(canvas_, box, colour::grey, 1);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int yy = box.y + 4 + row * static_cast<int>(i) + row / 2;
    legend_swatch(canvas_, {box.x + 8, yy}, entries[i]);
    put_text(canvas_, entries[i].name, {box.x + 44, yy + 5}, 0.5, colour::black);
  }
}

void Figure::scale_bar(double length, const std::string& label) {
  const double px = std::abs(map_x(x_.lo + length) - map_x(x_.lo));
  const cv::Point a(area_.x + 15, area_.y + area_.height - 18);
  const cv::Point b(a.x + static_cast<int>(std::lround(px)), a.y);
  cv::line(canvas_, a, b, colour::white, 7);
  cv::line(canvas_, a, b, colour::black, 3);
  put_text(canvas_, label, {a.x, a.y - 8}, 0.5, colour::white, 4);
  put_text(canvas_, label, {a.x, a.y - 8}, 0.5, colour::black, 1);
}

void Figure::draw_frame() {
  cv::rectangle(canvas_, area_, colour::black, 1);
  auto draw_ticks = [&](Range r, Scale s, bool is_x) {
    for (const auto& [v, lbl] : tick_labels(r, s)) {
      const cv::Size sz = text_size(lbl, kTickScale);
      if (is_x) {
        const int px = static_cast<int>(std::lround(map_x(v)));
        cv::line(canvas_, {px, area_.y + area_.height}, {px, area_.y + area_.height + 6},
                 colour::black, 1);
        put_text(canvas_, lbl, {px - sz.width / 2, area_.y + area_.height + 22}, kTickScale,
                 colour::black);
      } else {
        const int py = static_cast<int>(std::lround(map_y(v)));
        cv::line(canvas_, {area_.x - 6, py}, {area_.x, py}, colour::black, 1);
        put_text(canvas_, lbl, {area_.x - 10 - sz.width, py + sz.height / 2}, kTickScale,
                 colour::black);
      }
    }
  };
  draw_ticks(x_, options_.x_scale, true);
  if (options_.y_ticks) draw_ticks(y_, options_.y_scale, false);
  if (!options_.x_label.empty()) {
    const cv::Size sz = text_size(options_.x_label, 0.55);
    put_text(canvas_, options_.x_label,
             {area_.x + area_.width / 2 - sz.width / 2, area_.y + area_.height + 52}, 0.55,
             colour::black);
  }
  if (!options_.y_label.empty())
    put_vertical_text(canvas_, options_.y_label, {22, area_.y + area_.height / 2}, 0.55);
  if (!options_.title.empty()) {
    const cv::Size sz = text_size(options_.title, 0.65);
    put_text(canvas_, options_.title, {options_.width / 2 - sz.width / 2, 32}, 0.65, colour::black,
             1);
  }
  if (!options_.subtitle.empty()) {
    const cv::Size sz = text_size(options_.subtitle, 0.52);
    put_text(canvas_, options_.subtitle, {options_.width / 2 - sz.width / 2, 56}, 0.52,
             {60, 60, 60}, 1);
  }
  if (options_.colour_bar && colormap_ >= 0) draw_colour_bar();
}

void Figure::draw_colour_bar() {
  cv::Mat ramp(bar_.height, 1, CV_8U);
  for (int r = 0; r < bar_.height; ++r)
    ramp.at<unsigned char>(r) =
        static_cast<unsigned char>(255 - (255 * r) / std::max(1, bar_.height - 1));
  cv::Mat rgb;
  cv::applyColorMap(ramp, rgb, colormap_);
  cv::Mat wide;
  cv::resize(rgb, wide, bar_.size(), 0, 0, cv::INTER_NEAREST);
  wide.copyTo(canvas_(bar_));
  cv::rectangle(canvas_, bar_, colour::black, 1);
  const Range r = colour_range_;
  const auto t = ticks(r, Scale::linear, 5);
  const double step = t.size() > 1 ? t[1] - t[0] : 1.0;
  for (double v : t) {
    const int py = bar_.y + bar_.height -
                   static_cast<int>(std::lround((v - r.lo) / (r.hi - r.lo) * bar_.height));
    cv::line(canvas_, {bar_.x + bar_.width, py}, {bar_.x + bar_.width + 5, py}, colour::black, 1);
    put_text(canvas_, tick_label(v, step), {bar_.x + bar_.width + 8, py + 5}, 0.42, colour::black);
  }
  if (!options_.colour_bar_label.empty())
    put_vertical_text(
        canvas_, options_.colour_bar_label,
        {std::min(options_.width - 12, bar_.x + bar_.width + 78), bar_.y + bar_.height / 2}, 0.5);
}

cv::Mat Figure::render() {
  if (!frame_drawn_) {
    draw_frame();
    frame_drawn_ = true;
  }
  if (legend_entries_.empty()) return canvas_.clone();
  cv::Mat out;
  cv::vconcat(canvas_, legend_strip(canvas_.cols), out);
  return out;
}

void Figure::save_png(const std::filesystem::path& path) {
  plot::save_png(path, render());
}

cv::Mat side_by_side(const std::vector<cv::Mat>& pictures) {
  int height = 0;
  for (const auto& p : pictures) height = std::max(height, p.rows);
  std::vector<cv::Mat> padded;
  for (const auto& p : pictures) {
    cv::Mat q;
    cv::copyMakeBorder(p, q, 0, height - p.rows, 0, 0, cv::BORDER_CONSTANT, colour::white);
    padded.push_back(q);
  }
  cv::Mat out;
  cv::hconcat(padded, out);
  return out;
}

void save_png(const std::filesystem::path& path, const cv::Mat& picture) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", picture, bytes)) throw std::runtime_error("PNG encoding failed");
  io::write_text(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace hvi::plot
