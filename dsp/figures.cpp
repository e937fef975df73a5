#include "dsp/figures.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <opencv2/imgproc.hpp>

#include "core/plot.hpp"

namespace hvi::dsp {

namespace {

const cv::Scalar kSeriesColours[] = {plot::colour::blue, plot::colour::orange, plot::colour::green,
                                     plot::colour::red, plot::colour::purple};

// Microseconds from a reference: 0 when the record starts near t = 0; the
// record's start when it lies far from zero (an AE record at t = 3.99 s would
// read "3.99e+06" on every tick).
struct Clock {
  double offset_s = 0.0;
  std::string label = "time (us)";
  double us(double t_s) const { return (t_s - offset_s) * 1e6; }
};
Clock clock_for(double lo_s, double hi_s) {
  Clock c;
  if (std::abs(lo_s) > 20.0 * std::max(hi_s - lo_s, 1e-12)) {
    c.offset_s = lo_s;
    c.label = fmt::format("time after {:.6f} s (us)", lo_s);
  }
  return c;
}

std::string amplitude_label(const std::string& unit, bool normalise) {
  if (normalise) return "normalised amplitude";
  return unit.empty() ? "amplitude (unit not stated)" : "amplitude (" + unit + ")";
}

cv::Scalar mode_colour(const std::string& mode) {
  if (mode == "S0") return {255, 80, 255};
  if (mode == "A0") return plot::colour::red;
  if (mode == "S1") return plot::colour::cyan;
  if (mode == "A1") return plot::colour::orange;
  if (mode == "S2") return {255, 200, 120};
  return {160, 160, 255};
}

}  // namespace

void save_spectrum_png(const std::filesystem::path& path, const std::string& title,
                       const std::vector<SpectrumSeries>& series, double f_max_hz,
                       const SpectrumStyle& style) {
  // Each series' peak within the plotted band.
  std::vector<double> peaks;
  for (const auto& s : series) {
    double peak = 0.0;
    for (std::size_t k = 0; k < s.spectrum->f_hz.size() && s.spectrum->f_hz[k] <= f_max_hz; ++k)
      peak = std::max(peak, s.spectrum->amplitude[k]);
    peaks.push_back(peak);
  }
  double y_max = 0.0;
  for (double p : peaks) y_max = std::max(y_max, style.normalise ? 1.0 : p);
  if (!(y_max > 0.0)) y_max = 1.0;
  const double weakest = peaks.empty() ? y_max : *std::min_element(peaks.begin(), peaks.end());
  const bool log_amplitude =
      style.log_amplitude || (!style.normalise && series.size() > 1 && weakest < 0.05 * y_max);
  // Log frequency axis: A0 energy sits at tens of kHz, S0 up to MHz (paper, Figure 5).
  const double f_lo_hz = std::max(1e3, series.empty() ? 1e3 : 2.0 * series[0].spectrum->df_hz);
  const plot::Range y_range =
      log_amplitude ? plot::Range{1e-4 * y_max, 1.5 * y_max} : plot::Range{0.0, 1.08 * y_max};
  plot::Figure fig({f_lo_hz / 1e3, f_max_hz / 1e3}, y_range,
                   {.title = title,
                    .x_label = "frequency (kHz)",
                    .y_label = amplitude_label(style.unit, style.normalise),
                    .x_scale = plot::Scale::log,
                    .y_scale = log_amplitude ? plot::Scale::log : plot::Scale::linear});
  std::vector<plot::Figure::LegendEntry> legend;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Spectrum& sp = *series[i].spectrum;
    double peak = 0.0;
    for (double a : sp.amplitude) peak = std::max(peak, a);
    const double scale = style.normalise && peak > 0 ? 1.0 / peak : 1.0;
    std::vector<double> f, a;
    for (std::size_t k = 0; k < sp.f_hz.size() && sp.f_hz[k] <= f_max_hz; ++k) {
      f.push_back(sp.f_hz[k] / 1e3);
      // Below the axis on a log scale: clamp to its floor so the line stays whole.
      a.push_back(log_amplitude ? std::max(sp.amplitude[k] * scale, y_range.lo)
                                : sp.amplitude[k] * scale);
    }
    const cv::Scalar c = kSeriesColours[i % std::size(kSeriesColours)];
    fig.line(f, a, c, 2);
    const bool hidden = log_amplitude && peak * scale < y_range.lo;
    legend.push_back(
        {hidden ? series[i].label + " (below the axis: < 1e-4 of the peak)" : series[i].label, c});
  }
  fig.legend(legend);
  fig.save_png(path);
}

void save_scalogram_png(const std::filesystem::path& path, const std::string& title,
                        const Scalogram& s, const std::vector<ArrivalCurve>& curves,
                        std::optional<double> arrival_s, const std::string& caption) {
  const std::size_t nf = s.n_freq();
  const std::size_t nt = s.n_time;
  if (nf == 0 || nt == 0) return;
  double peak = 0.0;
  for (std::size_t i = 0; i < nf; ++i)
    for (std::size_t k = s.coi_begin[i]; k < s.coi_end[i]; ++k) peak = std::max(peak, s.at(i, k));
  if (!(peak > 0.0)) peak = 1.0;
  // Rows from the highest frequency (top) down; frequencies are log-spaced, so
  // rows are uniform on the log axis.
  cv::Mat values(static_cast<int>(nf), static_cast<int>(nt), CV_64F);
  cv::Mat mask(values.size(), CV_8U);
  for (std::size_t i = 0; i < nf; ++i) {
    const int row = static_cast<int>(nf - 1 - i);
    for (std::size_t k = 0; k < nt; ++k) {
      values.at<double>(row, static_cast<int>(k)) = std::min(1.0, s.at(i, k) / peak);
      mask.at<unsigned char>(row, static_cast<int>(k)) = s.reliable(i, k) ? 255 : 0;
    }
  }
  const Clock clock = clock_for(s.t0_s, s.time_s(nt - 1));
  const double t0_us = clock.us(s.t0_s);
  const double t1_us = clock.us(s.time_s(nt - 1));
  const double log_spaced =
      nf > 2 ? (s.f_hz[1] / s.f_hz[0]) / (s.f_hz[nf - 1] / s.f_hz[nf - 2]) : 1.0;
  const bool log_axis = std::abs(log_spaced - 1.0) < 1e-6;
  plot::Figure fig({t0_us, t1_us}, {s.f_hz.front() / 1e3, s.f_hz.back() / 1e3},
                   {.title = title,
                    .subtitle = caption,
                    .x_label = clock.label,
                    .y_label = "frequency (kHz)",
                    .y_scale = log_axis ? plot::Scale::log : plot::Scale::linear,
                    .colour_bar = true,
                    .colour_bar_label = "|W| / max (Morlet)",
                    .legend_below = true});
  fig.heat_map(values, {0.0, 1.0}, cv::COLORMAP_VIRIDIS, mask);
  std::vector<plot::Figure::LegendEntry> legend;
  for (const auto& c : curves) {
    std::vector<double> t, f;
    int shown = 0;
    for (std::size_t k = 0; k < c.f_hz.size(); ++k) {
      const double fk = c.f_hz[k];
      const bool in = fk >= s.f_hz.front() && fk <= s.f_hz.back() && std::isfinite(c.t_s[k]) &&
                      clock.us(c.t_s[k]) <= t1_us && clock.us(c.t_s[k]) >= t0_us;
      t.push_back(in ? clock.us(c.t_s[k]) : std::nan(""));
      f.push_back(fk / 1e3);
      shown += in;
    }
    if (shown < 2) continue;  // a mode outside the picture is not in its legend
    const bool dashed = c.mode[0] == 'A';
    fig.line(t, f, mode_colour(c.mode), 2, dashed);
    legend.push_back({c.mode + " (group velocity)", mode_colour(c.mode), dashed});
  }
  if (arrival_s) {
    const double ta = clock.us(*arrival_s);
    const std::vector<double> tx{ta, ta};
    const std::vector<double> fy{s.f_hz.front() / 1e3, s.f_hz.back() / 1e3};
    fig.line(tx, fy, plot::colour::white, 2, true);
    legend.push_back({"first-arrival pick", plot::colour::white, true});
  }
  fig.legend(legend);
  fig.save_png(path);
}

namespace {

cv::Scalar line_colour(const std::string& label) {
  if (label == "S0" || label == "A0") return mode_colour(label);
  return plot::colour::orange;
}

// The window a record section shows: the whole record when it is short; else
// from shortly before the first pick to past the last pick and the last
// arrival line, at least 200 samples.
std::pair<double, double> section_window(double t0_s, double dt_s, std::size_t n,
                                         const std::vector<SectionTrace>& traces,
                                         const SectionOptions& options) {
  const double t_end = t0_s + static_cast<double>(n - 1) * dt_s;
  if (n <= 20000) return {t0_s, t_end};
  double first = 1e300, last = -1e300;
  for (const auto& t : traces)
    if (t.pick_s) first = std::min(first, *t.pick_s), last = std::max(last, *t.pick_s);
  if (first > last) return {t0_s, t0_s + 20000 * dt_s};
  for (const auto& t : traces)
    for (const auto& l : options.lines)
      if (t.distance_m && l.speed_m_s > 0)
        last = std::max(last, options.origin_s + *t.distance_m / l.speed_m_s);
  const double span = std::max(last - first, 200.0 * dt_s);
  return {std::max(t0_s, first - 0.3 * span), std::min(t_end, last + span)};
}

}  // namespace

void save_record_section_png(const std::filesystem::path& path, double t0_s, double dt_s,
                             const std::vector<SectionTrace>& traces,
                             const SectionOptions& options) {
  if (traces.empty() || !(dt_s > 0.0)) return;
  const std::size_t n = traces.front().samples->size();
  if (n < 2) return;
  const auto [w0, w1] = section_window(t0_s, dt_s, n, traces, options);
  const bool by_distance = std::all_of(
      traces.begin(), traces.end(), [](const SectionTrace& t) { return t.distance_m.has_value(); });
  // Evenly stacked, nearest to the source at the top (in file order when the
  // distances are unknown): sensors at nearly one distance stay apart.
  std::vector<std::size_t> order(traces.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (by_distance)
    std::stable_sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) {
      return *traces[p].distance_m < *traces[q].distance_m;
    });
  std::vector<double> base(traces.size());
  for (std::size_t r = 0; r < order.size(); ++r)
    base[order[r]] = static_cast<double>(order.size() - r);
  const double half_height = 0.45;
  const plot::Range y_range{0.4, static_cast<double>(traces.size()) + 0.6};
  plot::FigureOptions fo;
  fo.title = options.title;
  fo.subtitle = "each trace scaled to its own peak" +
                (options.unit.empty() ? std::string() : " (" + options.unit + ")") +
                (by_distance ? "; nearest to the source at the top" : "");
  const Clock clock = clock_for(w0, w1);
  fo.x_label = clock.label;
  fo.y_label = by_distance ? "trace, by source distance" : "trace";
  fo.y_ticks = false;
  fo.height = std::clamp(200 + 60 * static_cast<int>(traces.size()), 520, 1300);
  fo.legend_below = true;
  plot::Figure fig({clock.us(w0), clock.us(w1)}, y_range, fo);

  const auto k0 = static_cast<std::size_t>(std::max(0.0, std::floor((w0 - t0_s) / dt_s)));
  const auto k1 = std::min(n, static_cast<std::size_t>(std::ceil((w1 - t0_s) / dt_s)) + 1);
  const int columns = std::max(1, fig.plot_area().width);
  const bool envelope = k1 - k0 > static_cast<std::size_t>(3 * columns);
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const std::vector<double>& x = *traces[i].samples;
    double peak = 0.0;
    for (std::size_t k = k0; k < k1; ++k)
      if (std::isfinite(x[k])) peak = std::max(peak, std::abs(x[k]));
    const double scale = peak > 0.0 ? half_height / peak : 0.0;
    std::vector<double> ts, ys;
    if (envelope) {  // min and max of each pixel column, drawn as one zig-zag
      const double per = static_cast<double>(k1 - k0) / columns;
      for (int c = 0; c < columns; ++c) {
        const auto a = k0 + static_cast<std::size_t>(c * per);
        const auto b = std::min(k1, k0 + static_cast<std::size_t>((c + 1) * per) + 1);
        double lo = 0.0, hi = 0.0;
        for (std::size_t k = a; k < b; ++k)
          if (std::isfinite(x[k])) lo = std::min(lo, x[k]), hi = std::max(hi, x[k]);
        const double t = clock.us(t0_s + (static_cast<double>(a) + 0.5 * per) * dt_s);
        ts.insert(ts.end(), {t, t});
        ys.insert(ys.end(), {base[i] + lo * scale, base[i] + hi * scale});
      }
    } else {
      for (std::size_t k = k0; k < k1; ++k) {
        ts.push_back(clock.us(t0_s + static_cast<double>(k) * dt_s));
        ys.push_back(std::isfinite(x[k]) ? base[i] + x[k] * scale : std::nan(""));
      }
    }
    fig.line(ts, ys, plot::colour::blue, 1);
    const std::string label = traces[i].distance_m ? fmt::format(" {}, {:.1f} mm", traces[i].label,
                                                                 *traces[i].distance_m * 1e3)
                                                   : " " + traces[i].label;
    fig.text(clock.us(w0), base[i] + 0.55 * half_height, label, plot::colour::black, 0.5);
    if (traces[i].pick_s && *traces[i].pick_s >= w0 && *traces[i].pick_s <= w1) {
      const double tp = clock.us(*traces[i].pick_s);
      const std::vector<double> px{tp, tp}, py{base[i] - half_height, base[i] + half_height};
      fig.line(px, py, plot::colour::green, 3);
    }
  }
  std::vector<plot::Figure::LegendEntry> legend{{"trace", plot::colour::blue},
                                                {"first-arrival pick", plot::colour::green}};
  if (by_distance) {
    // Each line is where that wave would be on each trace: t = origin + d / v,
    // joined from the nearest trace to the farthest.
    for (const auto& l : options.lines) {
      if (!(l.speed_m_s > 0.0)) continue;
      std::vector<double> lt, ly;
      for (std::size_t i : order) {
        const double t = clock.us(options.origin_s + *traces[i].distance_m / l.speed_m_s);
        lt.insert(lt.end(), {t, t});
        ly.insert(ly.end(), {base[i] + half_height, base[i] - half_height});
      }
      const bool dashed = l.label == "A0";
      fig.line(lt, ly, line_colour(l.label), 2, dashed);
      legend.push_back(
          {fmt::format("{} at {:.0f} m/s", l.label, l.speed_m_s), line_colour(l.label), dashed});
    }
  }
  fig.legend(legend);
  fig.save_png(path);
}

}  // namespace hvi::dsp
