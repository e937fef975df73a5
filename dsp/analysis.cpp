#include "dsp/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "core/io.hpp"
#include "dsp/mode_split.hpp"

namespace hvi::dsp {

namespace {

ChannelAnalysis analyze_samples(const std::string& id, std::span<const double> x, double t0_s,
                                double dt_s, const AnalysisOptions& options,
                                std::optional<double> trigger_s) {
  ChannelAnalysis out;
  out.id = id;
  const Pick pick = pick_arrival(x, t0_s, dt_s, options.pick, trigger_s);
  out.arrival_s = pick.arrival_s;
  out.pick_quality = pick.quality;
  double sum2 = 0.0;
  for (double v : x) {
    sum2 += v * v;
    out.peak_abs = std::max(out.peak_abs, std::abs(v));
  }
  out.rms = x.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(x.size()));
  SpectrumOptions spectrum_options = options.spectrum;
  if (spectrum_options.zero_pad_to == 0 && options.spectrum_oversampling > 1 &&
      x.size() < (std::size_t{1} << 18)) {
    // Interpolated bins make peaks of short records readable (a long one has
    // fine bins already); energies are unchanged.
    std::size_t n = 1;
    while (n < x.size() * options.spectrum_oversampling) n <<= 1;
    spectrum_options.zero_pad_to = n;
  }
  out.spectrum = spectrum(x, dt_s, spectrum_options);
  if (out.peak_abs > 0.0) {
    out.peak_frequency_hz = peak_frequency_hz(out.spectrum, options.spectrum_f_min_hz);
    out.energy_fraction_below_1mhz = energy_fraction_below(out.spectrum, 1e6);
  }
  const double nyquist_fraction = 0.45 / dt_s;
  const double f_max = std::min(options.scalogram_f_max_hz, nyquist_fraction);
  if (options.scalograms && x.size() >= 8 && f_max > options.scalogram_f_min_hz) {
    MorletOptions m;
    m.f_min_hz = options.scalogram_f_min_hz;
    m.f_max_hz = f_max;
    m.n_freq = options.scalogram_n_freq;
    std::size_t first = 0, count = x.size();
    if (count > options.scalogram_max_samples && options.scalogram_max_samples >= 8) {
      count = options.scalogram_max_samples;
      if (pick.arrival_s) {
        const double k = (*pick.arrival_s - t0_s) / dt_s - static_cast<double>(count) / 8.0;
        first = static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(x.size() - count)));
      }
    }
    out.scalogram = MorletTransform(count, dt_s, m)
                        .compute(x.subspan(first, count), t0_s + static_cast<double>(first) * dt_s);
  }
  return out;
}

}  // namespace

ChannelAnalysis analyze_channel(const Trace& trace, double t0_s, double dt_s,
                                const AnalysisOptions& options) {
  return analyze_samples(trace.id, trace.samples, t0_s, dt_s, options, trace.trigger_s);
}

Analysis analyze(const TraceSet& traces, const AnalysisOptions& options) {
  Analysis result;
  result.t0_s = traces.t0_s;
  result.dt_s = traces.dt_s;
  const std::vector<ModePair> pairs = split_modes(traces);
  std::map<std::string, const ModePair*> pair_of;
  for (const auto& p : pairs) pair_of[p.id] = &p;
  std::map<std::string, bool> done;
  for (const auto& trace : traces.traces) {
    const std::string gauge = io::gauge_id(trace.id);
    const auto it = pair_of.find(gauge);
    if (it == pair_of.end()) {
      result.gauges.push_back({trace.id,
                               analyze_channel(trace, traces.t0_s, traces.dt_s, options),
                               std::nullopt,
                               std::nullopt,
                               {trace.id}});
      continue;
    }
    if (done[gauge]) continue;
    done[gauge] = true;
    const ModePair& pair = *it->second;
    GaugeAnalysis g;
    g.id = gauge;
    g.channels = {gauge + ".top", gauge + ".bottom"};
    const Trace* top = traces.find(gauge + ".top");
    g.raw = analyze_channel(top ? *top : trace, traces.t0_s, traces.dt_s, options);
    g.raw.id = gauge;
    g.s0 = analyze_channel(pair.s0, traces.t0_s, traces.dt_s, options);
    AnalysisOptions a0_options = options;
    a0_options.pick.screen_s0 = false;  // A0 is not a first-arrival packet
    const double t_end = traces.time(traces.samples() - 1);
    const auto earliest = options.a0_earliest_s.find(gauge);
    std::string note;
    if (g.s0->arrival_s) {
      const double from = *g.s0->arrival_s;
      const double to = earliest != options.a0_earliest_s.end()
                            ? std::max(earliest->second, from + 4.0 * traces.dt_s)
                            : from + options.pick.screen_max_s;
      a0_options.pick.noise_span_s = std::make_pair(from, to);
      if (to >= t_end)
        note = "not arrived: A0 cannot arrive before t = " + std::to_string(to * 1e6) +
               " us and the record ends at " + std::to_string(t_end * 1e6) + " us";
    }
    g.a0 = analyze_channel(pair.a0, traces.t0_s, traces.dt_s, a0_options);
    if (!note.empty()) {
      g.a0->arrival_s.reset();
      g.a0->pick_quality = 0.0;
      g.a0->note = note;
    }
    // The gauge's first arrival is the S0 one (it leads, paper section 3.2).
    g.raw.arrival_s = g.s0->arrival_s;
    g.raw.pick_quality = g.s0->pick_quality;
    result.gauges.push_back(std::move(g));
  }
  return result;
}

std::vector<ArrivalCurve> arrival_curves(const DispersionCurves& curves, double distance_m,
                                         double origin_s, const std::vector<std::string>& modes) {
  std::vector<ArrivalCurve> out;
  for (const auto& mode : modes) {
    const auto available = curves.modes();
    if (std::find(available.begin(), available.end(), mode) == available.end()) continue;
    ArrivalCurve c;
    c.mode = mode;
    for (const auto& p : curves.curve(mode)) {
      if (!(p.group_m_s > 0.0)) {
        c.f_hz.push_back(p.f_hz);
        c.t_s.push_back(std::nan(""));  // backward-wave branch: no forward arrival
        continue;
      }
      c.f_hz.push_back(p.f_hz);
      c.t_s.push_back(origin_s + distance_m / p.group_m_s);
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace hvi::dsp
