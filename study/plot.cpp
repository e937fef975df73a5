#include "study/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/core.h>

#include "core/plot.hpp"

namespace hvi::study {

namespace {

// "0.4 mm" for a length key, else the value as typed.
std::string value_label(const std::string& key, const std::string& value) {
  if (key.size() > 2 && key.compare(key.size() - 2, 2, "_m") == 0) {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end != value.c_str() && *end == '\0') return fmt::format("{:g} mm", v * 1e3);
  }
  return value;
}

std::string short_key(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

}  // namespace

void render_png(const std::filesystem::path& path, const std::vector<Row>& rows,
                const std::string& metric, const Convergence& conv,
                const std::vector<std::size_t>& pareto) {
  std::vector<double> x(rows.size(), std::numeric_limits<double>::quiet_NaN()), y = x;
  double xlo = 1e300, xhi = 0, ylo = 1e300, yhi = 0;
  bool any_reference = false;
  for (const auto& g : conv.groups) any_reference |= g.reference.has_value();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto d = deviation(rows, i, metric, conv);
    if (!d || !(*d > 0) || !(rows[i].cpu_s > 0)) continue;
    x[i] = rows[i].cpu_s, y[i] = *d;
    xlo = std::min(xlo, x[i]), xhi = std::max(xhi, x[i]);
    ylo = std::min(ylo, y[i]), yhi = std::max(yhi, y[i]);
  }
  const bool empty = xhi == 0;
  if (empty) xlo = 1, xhi = 10, ylo = 1, yhi = 10;
  plot::FigureOptions fo;
  fo.title = fmt::format("hvi study: {} against CPU time", metric);
  const bool error_metric = is_error_metric(metric);
  fo.y_label = error_metric    ? metric
               : any_reference ? fmt::format("|{} - Richardson value|", metric)
                               : metric;
  fo.x_label = "CPU time of the run, s (all threads)";
  fo.subtitle = conv.key.empty() ? "no resolution.* key varied: no convergence order"
                                 : fmt::format("each line refines {}; grey: the Pareto front",
                                               short_key(conv.key));
  fo.x_scale = fo.y_scale = plot::Scale::log;
  fo.legend_below = true;  // never over a point
  plot::Figure fig({xlo / 1.6, xhi * 1.6}, {ylo / 2.0, yhi * 2.0}, fo);
  const cv::Scalar palette[] = {plot::colour::blue, plot::colour::orange, plot::colour::green,
                                plot::colour::red,  plot::colour::purple, plot::colour::cyan};
  std::vector<plot::Figure::LegendEntry> legend;
  auto draw_group = [&](const std::vector<std::size_t>& members, const cv::Scalar& colour,
                        const std::string& name) {
    std::vector<double> gx, gy;
    for (std::size_t i : members)
      if (std::isfinite(x[i])) gx.push_back(x[i]), gy.push_back(y[i]);
    if (gx.size() > 1) fig.line(gx, gy, colour, 2);
    for (std::size_t i : members) {
      if (!std::isfinite(x[i])) continue;
      std::string label;
      for (const auto& [k, v] : rows[i].settings)
        if (k == conv.key) label = value_label(k, v);
      fig.marker(x[i], y[i], plot::Marker::circle, colour, 9, label.empty() ? rows[i].id : label);
    }
    legend.push_back({name, colour, false, plot::Marker::circle});
  };
  std::vector<double> px, py;
  for (std::size_t i : pareto)
    if (std::isfinite(x[i])) px.push_back(x[i]), py.push_back(y[i]);
  if (px.size() > 1) fig.line(px, py, cv::Scalar(200, 200, 200), 9);
  if (px.size() == 1) fig.marker(px[0], py[0], plot::Marker::circle, cv::Scalar(200, 200, 200), 16);
  // Every point's place first, so that no label is put over a point drawn after it.
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (std::isfinite(x[i])) fig.keep_clear(x[i], y[i], 9);
  if (conv.groups.empty()) {
    std::vector<std::size_t> all(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) all[i] = i;
    draw_group(all, palette[0], "variants");
  }
  for (std::size_t k = 0; k < conv.groups.size(); ++k) {
    const auto& g = conv.groups[k];
    std::string name = g.label();
    if (g.order && g.converging) name += fmt::format(": order {:.2f}", *g.order);
    if (g.order && !g.converging) name += fmt::format(": ~ h^{:.2f}, not converging", *g.order);
    if (g.reference && !error_metric) name += fmt::format(", Richardson {:.5g}", *g.reference);
    if (!g.order && !g.note.empty()) name += ": " + g.note;
    if (g.order && !g.converging && !error_metric && !g.note.empty()) name += " (" + g.note + ")";
    draw_group(g.rows, palette[k % 6], name);
  }
  legend.push_back({"Pareto front (no run is both cheaper and closer)", plot::colour::grey, false,
                    std::nullopt});
  if (empty)
    fig.text(std::sqrt(xlo * xhi), std::sqrt(ylo * yhi),
             "no finished variant with a positive value", plot::colour::red, 0.6);
  fig.legend(legend);
  fig.save_png(path);
}

}  // namespace hvi::study
