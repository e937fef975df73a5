// hvi analyze: per-trace arrival, spectra and scalograms (with Rayleigh-Lamb
// arrival-time curves when the plate and the source distance are known).
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "apps/hvi/analysis_output.hpp"
#include "apps/hvi/commands.hpp"
#include "apps/hvi/inputs.hpp"
#include "apps/hvi/options.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/material.hpp"
#include "core/output_dir.hpp"
#include "dsp/analysis.hpp"
#include "dsp/figures.hpp"

namespace hvi::app {

namespace {

struct AnalyzeArgs {
  std::string traces;
  std::string trai;
  std::string material;
  double thickness_m = 0.0;
  std::string sensors;
  std::string source;  // "Y,Z" in metres
  double distance_m = 0.0;
  double origin_s = 0.0;
  std::string method = "threshold-cfd";
  std::string out;
  bool no_scalograms = false;
  bool force = false;
  std::string unit;
  bool log_amplitude = false;
};

// Two or three figures a gauge at ~0.1-0.3 s each: 128 gauges take about a minute.
constexpr std::size_t kMaxGauges = 128;

int run_analyze(const AnalyzeArgs& a) {
  const TraceSet traces = load_traces(a.traces, a.trai);
  std::set<std::string> gauges;
  for (const auto& t : traces.traces) gauges.insert(io::gauge_id(t.id));
  if (gauges.size() > kMaxGauges && !a.force)
    throw InputError(a.traces, fmt::format("{} gauges would draw about {} figures (minutes); at "
                                           "most {} without --force",
                                           gauges.size(), 3 * gauges.size(), kMaxGauges));
  AnalysisRequest request;
  request.source_label = a.traces;
  if (!a.material.empty()) request.material = a.material;
  request.thickness_m = a.thickness_m;
  request.origin_s = a.origin_s;
  request.unit = a.unit.empty() ? sample_unit(a.traces) : a.unit;
  request.log_amplitude = a.log_amplitude;
  if (a.distance_m > 0.0) request.distance_all_m = a.distance_m;
  if (!a.source.empty()) {
    const auto source = parse_pair(a.source, "--source");
    std::filesystem::path sensors_path = a.sensors;
    if (sensors_path.empty()) {
      const auto vaex = companion(a.traces, ".vaex");
      sensors_path =
          vaex ? *vaex : (std::filesystem::path(a.traces).parent_path() / "sensors.csv").string();
    }
    if (!std::filesystem::exists(sensors_path))
      throw InputError("--source", "needs --sensors (no " + sensors_path.string() + ")");
    const auto sensors = load_sensors(sensors_path.string());
    io::check_traces_match_sensors(traces, sensors, a.traces);
    for (const auto& s : sensors)
      request.distance_m[s.id] = std::hypot(s.y_m - source.first, s.z_m - source.second);
  }
  request.options.pick.method = dsp::parse_pick_method(a.method);
  request.options.scalograms = !a.no_scalograms;
  io::OutputDirectory out_dir(a.out, {"analysis.json", "waveforms.png"});
  const nlohmann::json report = write_analysis(traces, request, a.out);
  out_dir.finish();
  fmt::print("analysed {} gauges from {} -> {}\n", report["traces"].size(), a.traces,
             (std::filesystem::path(a.out) / "analysis.json").string());
  return 0;
}

}  // namespace

Runner add_analyze(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "Per-trace first arrival, FFT spectra and Morlet scalograms (S0/A0 split for "
      "two-face gauges), with Rayleigh-Lamb curves when the plate is given");
  cmd->add_option("traces", args->traces,
                  "traces: CSV, HDF5 (hvi traces or a simulation's gauges.h5) or a Vallen .tradb")
      ->required();
  cmd->add_option("--trai", args->trai, "Vallen .tradb: the records to read, e.g. 1-4");
  cmd->add_option("--material", args->material, "plate material (data/materials/NAME.toml)");
  cmd->add_option("--thickness", args->thickness_m, "plate thickness (m)");
  cmd->add_option("--sensors", args->sensors,
                  "sensors CSV (default: sensors.csv beside the traces) for --source");
  cmd->add_option("--source", args->source, "source position Y,Z (m): distances for the curves");
  cmd->add_option("--distance", args->distance_m, "source distance (m) for every trace")
      ->check(finite_number());
  cmd->add_option("--origin-time", args->origin_s, "time the source fired (s), default 0")
      ->check(finite_number());
  cmd->add_option("--method", args->method,
                  "arrival picker: threshold-cfd, threshold-aic, aic, sta-lta, threshold, hinkley");
  cmd->add_flag("--no-scalograms", args->no_scalograms, "spectra only");
  cmd->add_option("--unit", args->unit,
                  "unit of the samples for the axes (default: V for a Vallen .tradb, strain for "
                  "a simulation's gauges.h5, else not stated)");
  cmd->add_flag("--log-amplitude", args->log_amplitude,
                "spectra on a log amplitude axis (four decades): a weak mode next to a strong one");
  cmd->add_flag("--force", args->force, "analyse more than 128 gauges");
  cmd->add_option("--out", args->out, "output directory")->required();
  return [args] { return run_analyze(*args); };
}

}  // namespace hvi::app
