// hvi simulate SCENE.toml [--set key=value ...] --out DIR: runs a scene deck
// (sim/simulate.hpp) and writes summary.json, gauges.h5, traces.csv,
// sensors.csv and field snapshots into DIR. ^C stops the run cleanly: what was
// computed is written, summary.json says "interrupted": true, exit code 130.
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "apps/hvi/commands.hpp"
#include "apps/hvi/options.hpp"
#include "core/output_dir.hpp"
#include "sim/scene.hpp"
#include "sim/simulate.hpp"
#include "sim/work.hpp"

namespace hvi::app {

namespace {

struct SimulateArgs {
  std::string scene;
  std::vector<std::string> overrides;
  std::string out;
  int threads = 0;
  bool quiet = false;
  bool force = false;
  double checkpoint_interval_s = 0.0;
  std::string restart;
};

}  // namespace

Runner add_simulate(CLI::App& app, par::Comm comm) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate an impact scene (SPH near field, FE far field) and record its gauges");
  cmd->add_option("scene", args->scene, "scene deck (TOML), e.g. data/scenes/default.toml")
      ->required();
  cmd->add_option("--set", args->overrides,
                  "override a scene key by its dotted name, e.g. projectile.velocity_m_s=2500 "
                  "(repeatable)");
  cmd->add_option("--out", args->out, "output directory")->required();
  cmd->add_option("--threads", args->threads, "OpenMP threads (0: all)")
      ->capture_default_str()
      ->check(thread_count());
  add_checkpoint_flags(cmd, args->checkpoint_interval_s, args->restart);
  cmd->add_flag("--quiet", args->quiet, "no progress line");
  cmd->add_flag("--force", args->force,
                "simulate a scene beyond the work bounds (" + sim::describe({}) + ")");

  return [args, comm] {
    const sim::Scene scene = sim::load_scene(args->scene, args->overrides);
    if (!args->force) sim::check_work(scene, args->scene);
    sim::SimulateOptions options;
    options.threads = args->threads;
    options.checkpoint_interval_s = args->checkpoint_interval_s;
    options.restart = args->restart;
    options.comm = comm;
    if (comm.rank() != 0) return simulate_as_follower(scene, options);
    io::OutputDirectory out_dir(args->out,
                                {"summary.json", "gauges.h5", "traces.csv", "sensors.csv"});
    sim::InterruptGuard interrupt;
    options.out_dir = args->out;
    options.progress = !args->quiet;
    options.stop = interrupt.flag();
    const sim::SimulationSummary s = sim::simulate(scene, options);
    out_dir.finish();
    std::string effects;
    for (const auto& e : s.effects) effects += (effects.empty() ? "" : ",") + e;
    for (const auto& w : s.warnings) fmt::print(stderr, "hvi simulate: warning: {}\n", w);
    fmt::print("{}: {} steps, {} particles, {} elements, {:.1f} s wall, energy error {:.2e} [{}]\n",
               scene.name, s.steps, s.particles, s.elements, s.wall_s, s.energy_error, effects);
    const auto& tm = s.timing;
    fmt::print("cpu {:.1f} s: {}setup {:.2f} s, gauges {:.2f} s, output {:.2f} s\n", s.cpu_s,
               tm.sph && tm.fe ? fmt::format("sph {:.2f} s, fe {:.2f} s, ", *tm.sph, *tm.fe)
                               : fmt::format("coupled sph+fe+tie {:.2f} s, ", tm.coupled),
               tm.setup, tm.gauges, tm.output);
    if (s.hole_diameter_m)
      fmt::print("hole diameter {:.2f} mm (Maiden: {:.2f} mm)\n", *s.hole_diameter_m * 1e3,
                 s.maiden_hole_diameter_m.value_or(0.0) * 1e3);
    for (const auto& g : s.gauges)
      if (!g.covered)
        fmt::print("gauge {} at ({:g}, {:g}) m is not covered by the simulated region\n", g.id,
                   g.y_m, g.z_m);
    fmt::print("wrote {}/summary.json\n", args->out);
    if (s.interrupted) {
      fmt::print(stderr,
                 "hvi: interrupted at t = {:.4g} s; partial results written to {}; continue with "
                 "--restart {}/{}\n",
                 s.end_time_s, args->out, args->out, s.checkpoint);
      return interrupt.exit_code();
    }
    return 0;
  };
}

}  // namespace hvi::app
