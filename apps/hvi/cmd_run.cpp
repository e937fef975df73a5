// hvi run: the whole pipeline on a scene — simulate, analyse the gauge traces
// (S0/A0 split, spectra, scalograms with Rayleigh-Lamb curves), pick the
// first-arrival S0, locate the spot, and report the location error against the
// scene's true impact point in summary.json.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "apps/hvi/analysis_output.hpp"
#include "apps/hvi/commands.hpp"
#include "apps/hvi/options.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_dir.hpp"
#include "locate/locator.hpp"
#include "locate/render.hpp"
#include "sim/scene.hpp"
#include "sim/simulate.hpp"
#include "sim/work.hpp"

namespace hvi::app {

namespace {

struct RunArgs {
  std::string scene;
  std::vector<std::string> overrides;
  std::string out;
  std::string speed;  // empty: the target's plate (S0) speed; "auto": estimated
  int threads = 0;
  bool quiet = false;
  bool no_scalograms = false;
  bool force = false;
  double checkpoint_interval_s = 0.0;
  std::string restart;
};

// The simulation's summary.json, written once: with what the pipeline adds
// (write()), or, when the pipeline ends early (interrupted, an error in the
// analysis or location), as the simulation left it.
class SummaryOnExit {
 public:
  SummaryOnExit(std::filesystem::path path, const sim::SimulationSummary& summary)
      : path_(std::move(path)), summary_(summary) {}
  SummaryOnExit(const SummaryOnExit&) = delete;
  SummaryOnExit& operator=(const SummaryOnExit&) = delete;
  ~SummaryOnExit() {
    if (written_) return;
    try {
      write(summary_.to_json());
    } catch (...) {  // NOLINT(bugprone-empty-catch): an error is already on its way out
    }
  }
  // Before OutputDirectory::finish(), so that outputs.json lists it.
  void write() { write(summary_.to_json()); }
  void write(const nlohmann::json& extended) {
    io::write_json(path_, extended);
    written_ = true;
  }

 private:
  std::filesystem::path path_;
  const sim::SimulationSummary& summary_;
  bool written_ = false;
};

int run_pipeline(const RunArgs& a, const par::Comm& comm) {
  const sim::Scene scene = sim::load_scene(a.scene, a.overrides);
  if (!a.force) sim::check_work(scene, a.scene);
  // What would only fail after the simulation fails now.
  if (scene.time.gauge_rate_hz * scene.time.end_s < 16)
    throw InputError(a.scene, fmt::format("time.gauge_rate_hz: {:g} Hz over {:g} s is {:.3g} "
                                          "samples a gauge; `hvi run` needs at least 16 to "
                                          "pick and analyse them",
                                          scene.time.gauge_rate_hz, scene.time.end_s,
                                          scene.time.gauge_rate_hz * scene.time.end_s));
  if (scene.sensors.size() < 3)
    throw InputError(a.scene, fmt::format("{} sensor(s): `hvi run` locates the impact and needs at "
                                          "least 3 (`hvi simulate` runs without)",
                                          scene.sensors.size()));
  sim::SimulateOptions sim_options;
  sim_options.threads = a.threads;
  sim_options.checkpoint_interval_s = a.checkpoint_interval_s;
  sim_options.restart = a.restart;
  sim_options.comm = comm;
  // The other ranks share the simulation; rank 0 analyses and locates.
  if (comm.rank() != 0) return simulate_as_follower(scene, sim_options);
  const std::filesystem::path out = a.out;
  io::OutputDirectory out_dir(out, {"summary.json", "gauges.h5", "traces.csv", "sensors.csv",
                                    "arrivals.csv", "location.json", "image.png"});

  sim::InterruptGuard interrupt;
  sim_options.out_dir = out;
  sim_options.progress = !a.quiet;
  sim_options.stop = interrupt.flag();
  // summary.json is written once, below, with the location in it (or as the
  // simulation left it when a later stage stops the pipeline).
  sim_options.write_summary = false;
  const sim::SimulationSummary sim_summary = sim::simulate(scene, sim_options);
  SummaryOnExit summary_on_exit(out / "summary.json", sim_summary);
  for (const auto& w : sim_summary.warnings) fmt::print(stderr, "hvi run: warning: {}\n", w);
  fmt::print("simulated {}: {} steps, {} particles, {} elements, {:.1f} s wall\n", scene.name,
             sim_summary.steps, sim_summary.particles, sim_summary.elements, sim_summary.wall_s);
  if (sim_summary.interrupted) {
    fmt::print(stderr,
               "hvi: interrupted during the simulation; partial results in {}; continue with "
               "--restart {}/{}\n",
               a.out, a.out, sim_summary.checkpoint);
    summary_on_exit.write();
    out_dir.finish();
    return interrupt.exit_code();
  }
  const TraceSet& traces = sim_summary.traces;
  if (traces.traces.empty())
    throw InputError(a.scene,
                     "no sensor lies in the simulated region: nothing to analyse or locate");

  // Analysis: distances from the true impact point draw the dispersion curves.
  std::vector<Sensor> sensors;
  AnalysisRequest request;
  request.source_label = (out / "traces.csv").string();
  request.material = scene.target.material.name;
  request.thickness_m = scene.target.thickness_m;
  request.unit = "strain";
  for (const auto& s : sim_summary.sensors) {
    if (s.source == "none") continue;
    sensors.push_back({s.id, s.y_m, s.z_m});
    request.distance_m[s.id] = std::hypot(s.y_m - scene.impact.y_m, s.z_m - scene.impact.z_m);
  }
  request.options.scalograms = !a.no_scalograms;
  // The analysis picks the first-arrival S0, screened (paper, section 4.2), as
  // location needs it: one pick serves both, so they cannot disagree.
  std::vector<Arrival> arrivals;
  write_analysis(traces, request, out / "analysis", &arrivals);
  // ^C (or SIGTERM) after the simulation stops between stages: each output is whole.
  if (interrupt.requested()) {
    fmt::print(stderr, "hvi: interrupted after the analysis; results so far in {}\n", a.out);
    summary_on_exit.write();
    out_dir.finish();
    return interrupt.exit_code();
  }

  io::write_arrivals(out / "arrivals.csv", arrivals);

  locate::Options loc;
  // Default: estimate the speed when the sensors over-determine (y, z, t0, v);
  // otherwise the target's low-frequency S0 plate speed, as in the paper.
  if (a.speed.empty()) {
    if (sensors.size() < 5) loc.speed_m_s = scene.target.material.plate_speed_m_s();
  } else if (a.speed != "auto")
    loc.speed_m_s = parse_number(a.speed, "--speed");
  // The impact can be anywhere on the plate, not only inside the sensor array.
  loc.region = locate::Region{-0.5 * scene.target.size_y_m, 0.5 * scene.target.size_y_m,
                              -0.5 * scene.target.size_z_m, 0.5 * scene.target.size_z_m};
  loc.sensors_where = (out / "sensors.csv").string();
  loc.arrivals_where = (out / "arrivals.csv").string();
  const locate::Summary where = locate::locate(sensors, arrivals, loc);
  nlohmann::json location = locate::to_json(where);
  const double error_m = std::hypot(where.y_m - scene.impact.y_m, where.z_m - scene.impact.z_m);
  location["true_point"] = {{"y_m", scene.impact.y_m}, {"z_m", scene.impact.z_m}};
  location["error_m"] = error_m;
  locate::RenderOptions render;
  render.true_y_m = scene.impact.y_m;
  render.true_z_m = scene.impact.z_m;
  locate::render_png(out / "image.png", where, sensors, render);
  io::write_json(out / "location.json", location);

  nlohmann::json summary = sim_summary.to_json();
  summary["location"] = location;
  summary["error_m"] = error_m;
  summary["images"] = {{"location", "image.png"}, {"analysis", "analysis/"}};
  summary_on_exit.write(summary);
  out_dir.finish();
  for (const auto& w : where.warnings) fmt::print(stderr, "hvi run: warning: {}\n", w);
  if (sim_summary.first_contact_s)
    fmt::print("source time {:.3f} us (first contact {:.3f} us), speed {:.0f} m/s{}\n",
               where.t0_s * 1e6, *sim_summary.first_contact_s * 1e6, where.speed_m_s,
               where.speed_estimated ? " (estimated)" : "");
  fmt::print(
      "located ({:.2f}, {:.2f}) mm +- ({:.2f}, {:.2f}) mm; true ({:.2f}, {:.2f}) mm; error {:.3f} "
      "mm -> {}\n",
      where.y_m * 1e3, where.z_m * 1e3, where.sigma_y_m * 1e3, where.sigma_z_m * 1e3,
      scene.impact.y_m * 1e3, scene.impact.z_m * 1e3, error_m * 1e3,
      (out / "summary.json").string());
  return 0;
}

}  // namespace

Runner add_run(CLI::App& app, par::Comm comm) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Simulate a scene, analyse its gauge traces, pick the first-arrival S0 and locate the "
      "impact (summary.json gains location and error_m)");
  cmd->add_option("scene", a->scene, "scene deck (TOML), e.g. data/scenes/default.toml")
      ->required();
  cmd->add_option("--set", a->overrides, "override a scene key, e.g. projectile.angle_deg=32");
  cmd->add_option("--out", a->out, "output directory (default: out/<scene file name>)");
  cmd->add_option(
      "--speed", a->speed,
      "location speed in m/s, or 'auto' (default: auto with 5 or more sensors, else the "
      "target's S0 plate speed)");
  cmd->add_option("--threads", a->threads, "OpenMP threads (0: all)")
      ->capture_default_str()
      ->check(thread_count());
  add_checkpoint_flags(cmd, a->checkpoint_interval_s, a->restart);
  cmd->add_flag("--quiet", a->quiet, "no progress line");
  cmd->add_flag("--no-scalograms", a->no_scalograms, "spectra only in the analysis");
  cmd->add_flag("--force", a->force,
                "simulate a scene beyond the work bounds (" + sim::describe({}) + ")");
  return [a, comm] {
    if (!a->speed.empty() && a->speed != "auto") {
      const double v = parse_number(a->speed, "--speed");
      if (!(v >= 10.0 && v <= 1e5))
        throw InputError("--speed",
                         "expected a plate speed in m/s between 10 and 100000, or 'auto'");
    }
    if (a->out.empty())
      a->out = (std::filesystem::path("out") / std::filesystem::path(a->scene).stem()).string();
    return run_pipeline(*a, comm);
  };
}

}  // namespace hvi::app
