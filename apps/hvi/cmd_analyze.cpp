// hvi analyze: per-trace arrival, spectra and scalograms (with Rayleigh-Lamb
// arrival-time curves when the plate and the source distance are known).
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "apps/hvi/commands.hpp"
#include "apps/hvi/options.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/material.hpp"
#include "dsp/analysis.hpp"
#include "dsp/figures.hpp"

namespace hvi::app {

namespace {

struct AnalyzeArgs {
  std::string traces;
  std::string material;
  double thickness_m = 0.0;
  std::string sensors;
  std::string source;  // "Y,Z" in metres
  double distance_m = 0.0;
  double origin_s = 0.0;
  std::string method = "aic";
  std::string out;
  bool no_scalograms = false;
};

nlohmann::json channel_json(const dsp::ChannelAnalysis& c) {
  nlohmann::json j;
  j["arrival_s"] = c.arrival_s ? nlohmann::json(*c.arrival_s) : nlohmann::json(nullptr);
  j["pick_quality"] = c.pick_quality;
  j["peak_frequency_hz"] = c.peak_frequency_hz;
  j["energy_fraction_below_1mhz"] = c.energy_fraction_below_1mhz;
  j["rms"] = c.rms;
  j["peak_abs"] = c.peak_abs;
  return j;
}

int run_analyze(const AnalyzeArgs& a) {
  const TraceSet traces = io::read_traces(a.traces);
  std::optional<dsp::DispersionCurves> curves;
  if (!a.material.empty()) {
    if (!(a.thickness_m > 0.0) || !std::isfinite(a.thickness_m))
      throw InputError("--thickness",
                       "expected a positive plate thickness in metres with --material");
    const Material m = load_material(a.material);
    dsp::DispersionOptions d;
    d.f_max_hz = std::min(2e6, 0.5 / traces.dt_s);
    d.n_freq = 400;
    curves =
        dsp::rayleigh_lamb({m.longitudinal_speed_m_s(), m.shear_speed_m_s(), a.thickness_m}, d);
  }
  // Source distance per gauge: --distance for all, or --source with the sensors file.
  std::map<std::string, double> distance;
  std::optional<std::pair<double, double>> source;
  if (!a.source.empty()) source = parse_pair(a.source, "--source");
  if (source) {
    std::filesystem::path sensors_path = a.sensors;
    if (sensors_path.empty())
      sensors_path = std::filesystem::path(a.traces).parent_path() / "sensors.csv";
    if (!std::filesystem::exists(sensors_path))
      throw InputError("--source", "needs --sensors (no " + sensors_path.string() + ")");
    const auto sensors = io::read_sensors(sensors_path);
    io::check_traces_match_sensors(traces, sensors, a.traces);
    for (const auto& s : sensors)
      distance[s.id] = std::hypot(s.y_m - source->first, s.z_m - source->second);
  }
  dsp::AnalysisOptions options;
  options.pick.method = dsp::parse_pick_method(a.method);
  options.scalograms = !a.no_scalograms;
  const dsp::Analysis analysis = dsp::analyze(traces, options);

  const std::filesystem::path out = a.out;
  io::ensure_directory(out);
  const double f_max = std::min(2e6, 0.5 / traces.dt_s);
  nlohmann::json report;
  report["source_file"] = a.traces;
  report["sampling_rate_hz"] = 1.0 / traces.dt_s;
  report["samples"] = traces.samples();
  if (curves) {
    report["material"] = a.material;
    report["thickness_m"] = a.thickness_m;
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& g : analysis.gauges) {
    nlohmann::json j = channel_json(g.raw);
    j["id"] = g.id;
    j["channels"] = g.channels;
    const std::string stem = file_stem(g.id);
    std::optional<double> r;
    if (a.distance_m > 0.0) r = a.distance_m;
    if (auto it = distance.find(g.id); it != distance.end()) r = it->second;
    if (r) j["source_distance_m"] = *r;
    auto curves_for = [&](const std::vector<std::string>& modes) {
      if (!curves || !r) return std::vector<dsp::ArrivalCurve>{};
      return dsp::arrival_curves(*curves, *r, a.origin_s, modes);
    };
    nlohmann::json images;
    const std::vector<std::string> all_modes{"S0", "S1", "S2", "A0", "A1", "A2"};
    if (g.s0 && g.a0) {
      j["S0"] = channel_json(*g.s0);
      j["A0"] = channel_json(*g.a0);
      images["spectrum"] = stem + "_spectrum.png";
      dsp::save_spectrum_png(
          out / (stem + "_spectrum.png"), g.id + ": S0 and A0 amplitude spectra",
          {{"S0 (top+bottom)/2", &g.s0->spectrum}, {"A0 (top-bottom)/2", &g.a0->spectrum}}, f_max);
      if (options.scalograms) {
        images["scalogram_S0"] = stem + "_S0_scalogram.png";
        images["scalogram_A0"] = stem + "_A0_scalogram.png";
        dsp::save_scalogram_png(out / (stem + "_S0_scalogram.png"), g.id + ": S0 Morlet scalogram",
                                g.s0->scalogram, curves_for({"S0", "S1", "S2"}), g.s0->arrival_s);
        dsp::save_scalogram_png(out / (stem + "_A0_scalogram.png"), g.id + ": A0 Morlet scalogram",
                                g.a0->scalogram, curves_for({"A0", "A1", "A2"}), std::nullopt);
      }
    } else {
      images["spectrum"] = stem + "_spectrum.png";
      dsp::save_spectrum_png(out / (stem + "_spectrum.png"), g.id + ": amplitude spectrum",
                             {{g.id, &g.raw.spectrum}}, f_max);
      if (options.scalograms) {
        images["scalogram"] = stem + "_scalogram.png";
        dsp::save_scalogram_png(out / (stem + "_scalogram.png"), g.id + ": Morlet scalogram",
                                g.raw.scalogram, curves_for(all_modes), g.raw.arrival_s);
      }
    }
    j["images"] = images;
    list.push_back(std::move(j));
  }
  report["traces"] = std::move(list);
  io::write_json(out / "analysis.json", report);
  fmt::print("analysed {} gauges from {} -> {}\n", analysis.gauges.size(), a.traces,
             (out / "analysis.json").string());
  return 0;
}

}  // namespace

Runner add_analyze(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "Per-trace first arrival, FFT spectra and Morlet scalograms (S0/A0 split for "
      "two-face gauges), with Rayleigh-Lamb curves when the plate is given");
  cmd->add_option("traces", args->traces, "traces CSV or HDF5")->required();
  cmd->add_option("--material", args->material, "plate material (data/materials/NAME.toml)");
  cmd->add_option("--thickness", args->thickness_m, "plate thickness (m)");
  cmd->add_option("--sensors", args->sensors,
                  "sensors CSV (default: sensors.csv beside the traces) for --source");
  cmd->add_option("--source", args->source, "source position Y,Z (m): distances for the curves");
  cmd->add_option("--distance", args->distance_m, "source distance (m) for every trace");
  cmd->add_option("--origin-time", args->origin_s, "time the source fired (s), default 0");
  cmd->add_option("--method", args->method, "arrival picker: aic, sta-lta, threshold, hinkley");
  cmd->add_flag("--no-scalograms", args->no_scalograms, "spectra only");
  cmd->add_option("--out", args->out, "output directory")->required();
  return [args] { return run_analyze(*args); };
}

}  // namespace hvi::app
