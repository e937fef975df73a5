// hvi study SCENE --vary KEY=V1,V2,... [--vary ...] --metric NAME --out DIR: every combination
// of the varied keys as a child `hvi run`, then study.csv, study.json and study.png (study/).
// hvi study --plan SCENE --budget 30min [--out DIR]: which resolution the budget buys, from the
// study in DIR (study/plan.hpp).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "apps/hvi/commands.hpp"
#include "apps/hvi/options.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "sim/interrupt.hpp"
#include "sim/work.hpp"
#include "study/plan.hpp"
#include "study/study.hpp"

namespace hvi::app {

namespace {

struct StudyArgs {
  std::string scene;
  std::string plan_scene;
  std::vector<std::string> overrides;
  std::vector<std::string> varies;
  std::string metric = "error_m";
  std::string out;
  std::string budget;
  int jobs = 1;
  int threads = 0;
  bool quiet = false;
  bool force = false;
  bool simulate_only = false;
};

std::string duration(double s) {
  if (s >= 3600) return fmt::format("{:.1f} h", s / 3600);
  if (s >= 60) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.0f} s", s);
}

int run_plan(const StudyArgs& a) {
  study::PlanOptions po;
  po.scene = a.plan_scene;
  po.overrides = a.overrides;
  po.study_dir = a.out;
  po.metric = a.metric;
  po.budget_s = study::parse_duration(a.budget);
  const study::Plan plan = study::make_plan(po);
  fmt::print(
      "cost model from {} runs in {}: {:.3g} s per particle-step + {:.3g} s per "
      "element-step (wall, as the study ran them)\n",
      plan.runs, a.out, plan.s_per_particle_step, plan.s_per_element_step);
  if (plan.order)
    fmt::print("{} deviation ~ {:.3g} h^{:.2f} over {}\n", study::metric_key(a.metric),
               std::exp(*plan.log_coefficient), *plan.order, plan.resolution_key);
  // sim::estimate_work counts the whole plate and projectile (no symmetry credit).
  fmt::print("{:>8} {:>10} {:>10} {:>11} {:>11} {:>11} {:>13}\n", "scale", "sph_mm", "fe_mm",
             "particles*", "elements*", "wall", study::metric_key(a.metric));
  nlohmann::json j{{"budget_s", po.budget_s},
                   {"s_per_particle_step", plan.s_per_particle_step},
                   {"s_per_element_step", plan.s_per_element_step},
                   {"runs", plan.runs},
                   {"resolution_key", plan.resolution_key},
                   {"candidates", nlohmann::json::array()}};
  if (plan.order) j["order"] = *plan.order;
  for (std::size_t k = 0; k < plan.candidates.size(); ++k) {
    const auto& c = plan.candidates[k];
    fmt::print("{:>8.3g} {:>10.3g} {:>10.3g} {:>11.3g} {:>11.3g} {:>11} {:>13}{}\n", c.scale,
               c.sph_spacing_m * 1e3, c.fe_size_m * 1e3, c.particles, c.elements,
               duration(c.wall_s), c.deviation ? fmt::format("{:.3g}", *c.deviation) : "-",
               plan.chosen == k ? "  <- fits the budget" : "");
    nlohmann::json jc{{"scale", c.scale},         {"sph_spacing_m", c.sph_spacing_m},
                      {"fe_size_m", c.fe_size_m}, {"particles", c.particles},
                      {"elements", c.elements},   {"steps", c.steps},
                      {"wall_s", c.wall_s},       {"fits", c.fits}};
    if (c.deviation) jc["predicted"] = *c.deviation;
    j["candidates"].push_back(jc);
  }
  fmt::print("* estimated for the whole model (sim/work.hpp: no symmetry credit)\n");
  if (plan.chosen) {
    const auto& c = plan.candidates[*plan.chosen];
    j["chosen"] = *plan.chosen;
    fmt::print(
        "within {}: --set resolution.sph_spacing_m={:.4g} --set resolution.fe_size_m={:.4g} "
        "(predicted {})\n",
        duration(po.budget_s), c.sph_spacing_m, c.fe_size_m, duration(c.wall_s));
  } else {
    fmt::print("no candidate fits {}\n", duration(po.budget_s));
  }
  io::write_json(std::filesystem::path(a.out) / "plan.json", j);
  return 0;
}

int run_grid(const StudyArgs& a, const par::Comm& comm) {
  study::Options o;
  o.scene = a.scene;
  o.overrides = a.overrides;
  for (const auto& v : a.varies) o.varies.push_back(study::parse_vary(v));
  o.metric = a.metric;
  o.out = a.out;
  o.exe = std::filesystem::read_symlink("/proc/self/exe");
  o.simulate_only = a.simulate_only;
  o.jobs = a.jobs;
  o.threads = a.threads;
  o.force = a.force;
  o.progress = !a.quiet;
  sim::InterruptGuard interrupt;
  o.stop = interrupt.flag();
  o.comm = comm;
  o.progress = o.progress && comm.rank() == 0;
  const study::Summary s = study::run_study(o);
  // Under mpirun rank 0 reports for all.
  if (comm.rank() != 0)
    return s.interrupted ? (interrupt.requested() ? interrupt.exit_code() : 130)
                         : (s.failed > 0 ? 1 : 0);
  fmt::print("{} variant{}: {} run, {} reused, {} failed{}\n", s.rows.size(),
             s.rows.size() == 1 ? "" : "s", s.ran, s.reused, s.failed,
             s.interrupted ? ", interrupted" : "");
  for (const auto& g : s.convergence.groups) {
    std::string line;
    if (g.order) line += fmt::format("{} {:.2f}", g.converging ? "order" : "slope", *g.order);
    if (g.reference && !study::is_error_metric(study::metric_key(a.metric)))
      line += fmt::format(", Richardson {:.6g}", *g.reference);
    if (!g.note.empty()) line += (line.empty() ? "" : "; ") + g.note;
    fmt::print("  {}: {}\n", g.label(), line);
  }
  fmt::print("wrote {0}/study.csv, {0}/study.png, {0}/study.json\n", a.out);
  if (s.interrupted) {
    fmt::print(stderr,
               "hvi: study interrupted; finished variants are kept, run it again to go on\n");
    return interrupt.exit_code();
  }
  return s.failed > 0 ? 1 : 0;
}

}  // namespace

Runner add_study(CLI::App& app, par::Comm comm) {
  auto a = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Run a scene over a grid of settings (--vary), and show each variant's metric against its "
      "CPU time: study.csv, study.png (Pareto front, convergence order, Richardson value)");
  cmd->add_option("scene", a->scene, "scene deck (TOML), e.g. data/scenes/default.toml");
  cmd->add_option("--plan", a->plan_scene,
                  "predict, from the study in --out, which resolution of this scene fits --budget");
  cmd->add_option("--budget", a->budget, "with --plan: wall time, e.g. 30min, 2h, 900s");
  cmd->add_option("--vary", a->varies,
                  "KEY=V1,V2,...: a scene key and its values (repeatable; every combination runs)");
  cmd->add_option("--set", a->overrides, "override a scene key in every variant (repeatable)");
  cmd->add_option("--metric", a->metric,
                  "summary.json number to study: error_m, hole (hole_diameter_m), energy_error, "
                  "gauges.<id>.arrival_s, location.sigma_y_m, ...")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "study directory (default: out/study-<scene file name>)");
  cmd->add_option("--jobs", a->jobs, "variants run side by side")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_option("--threads", a->threads, "OpenMP threads per variant (0: the cores / jobs)")
      ->capture_default_str()
      ->check(thread_count());
  cmd->add_flag("--simulate-only", a->simulate_only,
                "run `hvi simulate` (no analysis or location) for each variant");
  cmd->add_flag("--quiet", a->quiet, "no progress line");
  cmd->add_flag("--force", a->force,
                "run variants beyond the work bounds (" + sim::describe({}) + ")");
  return [a, comm] {
    const bool plan = !a->plan_scene.empty();
    if (plan == !a->scene.empty())
      throw InputError("hvi study", "give either SCENE (a study) or --plan SCENE (a plan)");
    if (plan && a->budget.empty()) throw InputError("--budget", "--plan needs a time budget");
    if (!plan && !a->budget.empty()) throw InputError("--budget", "only with --plan");
    if (plan && !a->varies.empty()) throw InputError("--vary", "not with --plan");
    const std::string scene = plan ? a->plan_scene : a->scene;
    if (a->out.empty())
      a->out =
          (std::filesystem::path("out") / ("study-" + std::filesystem::path(scene).stem().string()))
              .string();
    // A plan is one process's arithmetic: under mpirun, rank 0 makes it.
    if (plan) return comm.rank() == 0 ? run_plan(*a) : 0;
    return run_grid(*a, comm);
  };
}

}  // namespace hvi::app
