#include "apps/hvi/analysis_output.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "apps/hvi/options.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/material.hpp"
#include "dsp/figures.hpp"
#include "dsp/mode_split.hpp"

namespace hvi::app {

namespace {

nlohmann::json channel_json(const dsp::ChannelAnalysis& c) {
  nlohmann::json j;
  j["arrival_s"] = c.arrival_s ? nlohmann::json(*c.arrival_s) : nlohmann::json(nullptr);
  j["pick_quality"] = c.pick_quality;
  j["peak_frequency_hz"] = c.peak_frequency_hz;
  j["energy_fraction_below_1mhz"] = c.energy_fraction_below_1mhz;
  j["rms"] = c.rms;
  j["peak_abs"] = c.peak_abs;
  if (!c.note.empty()) j["note"] = c.note;
  return j;
}

std::string fs_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

nlohmann::json write_analysis(const TraceSet& traces, const AnalysisRequest& request,
                              const std::filesystem::path& out,
                              std::vector<Arrival>* first_arrivals) {
  std::optional<dsp::DispersionCurves> curves;
  if (request.material) {
    if (!(request.thickness_m > 0.0) || !std::isfinite(request.thickness_m))
      throw InputError("--thickness",
                       "expected a positive plate thickness in metres with --material");
    if (request.thickness_m > 0.1)
      throw InputError("--thickness",
                       "a thin plate is at most 0.1 m thick (the value is in "
                       "metres: 0.002 for 2 mm)");
    if (request.thickness_m < 1e-4)
      throw InputError("--thickness",
                       "a plate for Lamb waves is at least 0.1 mm thick (the "
                       "value is in metres: 0.002 for 2 mm)");
    const Material m = load_material(*request.material);
    dsp::DispersionOptions d;
    d.f_max_hz = std::min(2e6, 0.5 / traces.dt_s);
    // A slowly sampled record (1 kHz: f_max 500 Hz) still gets its curves.
    d.f_min_hz = std::min(d.f_min_hz, d.f_max_hz / 100.0);
    d.n_freq = 400;
    curves = dsp::rayleigh_lamb(
        {m.longitudinal_speed_m_s(), m.shear_speed_m_s(), request.thickness_m}, d);
  }
  dsp::AnalysisOptions options = request.options;
  if (curves) {
    // The earliest an A0 packet can arrive: its fastest group velocity in the band.
    double a0_max = 0.0;
    for (const auto& p : curves->curve("A0")) a0_max = std::max(a0_max, p.group_m_s);
    for (const auto& t : traces.traces) {
      const std::string g = io::gauge_id(t.id);
      std::optional<double> r = request.distance_all_m;
      if (auto it = request.distance_m.find(g); it != request.distance_m.end()) r = it->second;
      if (r && a0_max > 0.0) options.a0_earliest_s[g] = request.origin_s + *r / a0_max;
    }
  }
  double s0_max = 0.0, a0_fastest = 0.0;
  if (curves) {
    for (const auto& p : curves->curve("S0")) s0_max = std::max(s0_max, p.group_m_s);
    for (const auto& p : curves->curve("A0")) a0_fastest = std::max(a0_fastest, p.group_m_s);
  }
  const dsp::Analysis analysis = dsp::analyze(traces, options);
  if (first_arrivals) {
    // A gauge's raw pick is its S0 one for a pair, else its channel's, picked
    // on the samples pick_arrivals picks; a lone ".top" keeps its trace id here.
    first_arrivals->clear();
    for (const auto& g : analysis.gauges)
      first_arrivals->push_back({io::gauge_id(g.id), g.raw.arrival_s, g.raw.pick_quality});
  }
  io::ensure_directory(out);
  const double f_max = std::min(2e6, 0.5 / traces.dt_s);
  nlohmann::json report;
  report["source_file"] = request.source_label;
  report["sampling_rate_hz"] = 1.0 / traces.dt_s;
  report["samples"] = traces.samples();
  if (curves) {
    report["material"] = *request.material;
    report["thickness_m"] = request.thickness_m;
  }
  nlohmann::json list = nlohmann::json::array();
  std::set<std::string> stems;
  const dsp::SpectrumStyle style{.unit = request.unit, .log_amplitude = request.log_amplitude};
  if (!request.unit.empty()) report["unit"] = request.unit;
  for (const auto& g : analysis.gauges) {
    nlohmann::json j = channel_json(g.raw);
    j["id"] = g.id;
    j["channels"] = g.channels;
    // Ids that map to one file name ("a b", "a_b", "a:b") get numbered stems.
    std::string stem = file_stem(g.id);
    for (int k = 2; !stems.insert(stem).second; ++k)
      stem = file_stem(g.id) + "-" + std::to_string(k);
    std::optional<double> r = request.distance_all_m;
    if (auto it = request.distance_m.find(g.id); it != request.distance_m.end()) r = it->second;
    if (r) j["source_distance_m"] = *r;
    auto curves_for = [&](const std::vector<std::string>& modes) {
      if (!curves || !r) return std::vector<dsp::ArrivalCurve>{};
      return dsp::arrival_curves(*curves, *r, request.origin_s, modes);
    };
    nlohmann::json images;
    images["spectrum"] = stem + "_spectrum.png";
    if (g.s0 && g.a0) {
      j["S0"] = channel_json(*g.s0);
      j["A0"] = channel_json(*g.a0);
      dsp::save_spectrum_png(
          out / (stem + "_spectrum.png"), g.id + ": S0 and A0 amplitude spectra",
          {{"S0 (top+bottom)/2", &g.s0->spectrum}, {"A0 (top-bottom)/2", &g.a0->spectrum}}, f_max,
          style);
      if (request.options.scalograms) {
        images["scalogram_S0"] = stem + "_S0_scalogram.png";
        images["scalogram_A0"] = stem + "_A0_scalogram.png";
        dsp::save_scalogram_png(out / (stem + "_S0_scalogram.png"), g.id + ": S0 Morlet scalogram",
                                g.s0->scalogram, curves_for({"S0", "S1", "S2"}), g.s0->arrival_s,
                                g.s0->note);
        dsp::save_scalogram_png(out / (stem + "_A0_scalogram.png"), g.id + ": A0 Morlet scalogram",
                                g.a0->scalogram, curves_for({"A0", "A1", "A2"}), std::nullopt,
                                g.a0->note);
      }
    } else {
      dsp::save_spectrum_png(out / (stem + "_spectrum.png"), g.id + ": amplitude spectrum",
                             {{g.id, &g.raw.spectrum}}, f_max, style);
      if (request.options.scalograms) {
        images["scalogram"] = stem + "_scalogram.png";
        dsp::save_scalogram_png(out / (stem + "_scalogram.png"), g.id + ": Morlet scalogram",
                                g.raw.scalogram, curves_for({"S0", "S1", "S2", "A0", "A1", "A2"}),
                                g.raw.arrival_s);
      }
    }
    j["images"] = images;
    list.push_back(std::move(j));
  }
  report["traces"] = std::move(list);

  // The record section: the channel each gauge was picked on (S0 half of a pair).
  const std::vector<dsp::ModePair> pairs = dsp::split_modes(traces);
  std::vector<dsp::SectionTrace> section;
  bool all_distances = true;
  for (const auto& g : analysis.gauges) {
    dsp::SectionTrace st;
    st.label = g.s0 ? g.id + " S0" : g.id;
    if (g.s0) {
      for (const auto& p : pairs)
        if (p.id == g.id) st.samples = &p.s0.samples;
      st.pick_s = g.s0->arrival_s;
    } else {
      st.samples = &traces.find(g.channels.front())->samples;
      st.pick_s = g.raw.arrival_s;
    }
    if (!st.samples) continue;
    std::optional<double> r = request.distance_all_m;
    if (auto it = request.distance_m.find(g.id); it != request.distance_m.end()) r = it->second;
    st.distance_m = r;
    all_distances = all_distances && r.has_value();
    section.push_back(std::move(st));
  }
  dsp::SectionOptions so;
  so.title = "record section: " + fs_name(request.source_label);
  so.unit = request.unit;
  so.origin_s = request.origin_s;
  if (s0_max > 0.0) so.lines.push_back({"S0", s0_max});
  if (a0_fastest > 0.0) so.lines.push_back({"A0", a0_fastest});
  dsp::save_record_section_png(out / "waveforms.png", traces.t0_s, traces.dt_s, section, so);
  report["images"] = {{"waveforms", "waveforms.png"}};
  if (!curves)
    report["dispersion_curves"] =
        "not drawn: the plate is not known (give --material and --thickness)";
  else if (!all_distances)
    report["dispersion_curves"] =
        "not drawn on every image: the source distance is not known (give --source Y,Z with "
        "sensors, or --distance)";
  else
    report["dispersion_curves"] = "drawn";
  io::write_json(out / "analysis.json", report);
  return report;
}

}  // namespace hvi::app
