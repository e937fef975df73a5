#include "dsp/figures.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/plot.hpp"

namespace hvi::dsp {

namespace {

const cv::Scalar kSeriesColours[] = {plot::colour::blue, plot::colour::orange, plot::colour::green,
                                     plot::colour::red, plot::colour::purple};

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
                       const std::vector<SpectrumSeries>& series, double f_max_hz, bool normalise) {
  double y_max = 0.0;
  for (const auto& s : series) {
    double peak = 0.0;
    for (std::size_t k = 0; k < s.spectrum->f_hz.size() && s.spectrum->f_hz[k] <= f_max_hz; ++k)
      peak = std::max(peak, s.spectrum->amplitude[k]);
    y_max = std::max(y_max, normalise ? 1.0 : peak);
  }
  if (!(y_max > 0.0)) y_max = 1.0;
  // Log frequency axis: A0 energy sits at tens of kHz, S0 up to MHz (paper, Figure 5).
  const double f_lo_hz = std::max(1e3, series.empty() ? 1e3 : 2.0 * series[0].spectrum->df_hz);
  plot::Figure fig({f_lo_hz / 1e3, f_max_hz / 1e3}, {0.0, 1.08 * y_max},
                   {.title = title,
                    .x_label = "frequency (kHz)",
                    .y_label = normalise ? "normalised amplitude" : "amplitude (strain)",
                    .x_scale = plot::Scale::log});
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Spectrum& sp = *series[i].spectrum;
    double peak = 0.0;
    for (double a : sp.amplitude) peak = std::max(peak, a);
    const double scale = normalise && peak > 0 ? 1.0 / peak : 1.0;
    std::vector<double> f, a;
    for (std::size_t k = 0; k < sp.f_hz.size() && sp.f_hz[k] <= f_max_hz; ++k) {
      f.push_back(sp.f_hz[k] / 1e3);
      a.push_back(sp.amplitude[k] * scale);
    }
    const cv::Scalar c = kSeriesColours[i % std::size(kSeriesColours)];
    fig.line(f, a, c, 2);
    legend.emplace_back(series[i].label, c);
  }
  fig.legend(legend);
  fig.save_png(path);
}

void save_scalogram_png(const std::filesystem::path& path, const std::string& title,
                        const Scalogram& s, const std::vector<ArrivalCurve>& curves,
                        std::optional<double> arrival_s) {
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
  const double t0_us = s.t0_s * 1e6;
  const double t1_us = s.time_s(nt - 1) * 1e6;
  const double log_spaced =
      nf > 2 ? (s.f_hz[1] / s.f_hz[0]) / (s.f_hz[nf - 1] / s.f_hz[nf - 2]) : 1.0;
  const bool log_axis = std::abs(log_spaced - 1.0) < 1e-6;
  plot::Figure fig({t0_us, t1_us}, {s.f_hz.front() / 1e3, s.f_hz.back() / 1e3},
                   {.title = title,
                    .x_label = "time (us)",
                    .y_label = "frequency (kHz)",
                    .y_scale = log_axis ? plot::Scale::log : plot::Scale::linear,
                    .colour_bar = true,
                    .colour_bar_label = "|W| / max (Morlet)"});
  fig.heat_map(values, {0.0, 1.0}, cv::COLORMAP_VIRIDIS, mask);
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (const auto& c : curves) {
    std::vector<double> t, f;
    for (std::size_t k = 0; k < c.f_hz.size(); ++k) {
      const double fk = c.f_hz[k];
      const bool in = fk >= s.f_hz.front() && fk <= s.f_hz.back() && std::isfinite(c.t_s[k]) &&
                      c.t_s[k] * 1e6 <= t1_us && c.t_s[k] * 1e6 >= t0_us;
      t.push_back(in ? c.t_s[k] * 1e6 : std::nan(""));
      f.push_back(fk / 1e3);
    }
    fig.line(t, f, mode_colour(c.mode), 2, c.mode[0] == 'A');
    legend.emplace_back(c.mode + " (group velocity)", mode_colour(c.mode));
  }
  if (arrival_s) {
    const double ta = *arrival_s * 1e6;
    const std::vector<double> tx{ta, ta};
    const std::vector<double> fy{s.f_hz.front() / 1e3, s.f_hz.back() / 1e3};
    fig.line(tx, fy, plot::colour::orange, 1, true);
    legend.emplace_back("first-arrival pick", plot::colour::orange);
  }
  fig.legend(legend);
  fig.save_png(path);
}

}  // namespace hvi::dsp
