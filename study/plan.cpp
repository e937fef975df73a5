#include "study/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <tuple>

#include <fmt/core.h>

#include "core/error.hpp"
#include "sim/scene.hpp"
#include "sim/work.hpp"
#include "study/analysis.hpp"
#include "study/study.hpp"

namespace hvi::study {

namespace {

namespace fs = std::filesystem;

struct Measured {
  Row row;
  sim::WorkEstimate work;
};

// wall = a P + b E over the runs, a, b >= 0.
std::pair<double, double> fit_cost(const std::vector<Measured>& m) {
  double pp = 0, pe = 0, ee = 0, pw = 0, ew = 0;
  for (const auto& r : m) {
    const double P = r.work.particle_steps(), E = r.work.element_steps(), w = r.row.wall_s;
    pp += P * P, pe += P * E, ee += E * E, pw += P * w, ew += E * w;
  }
  const double det = pp * ee - pe * pe;
  if (det > 1e-9 * pp * ee) {
    const double a = (pw * ee - ew * pe) / det, b = (ew * pp - pw * pe) / det;
    if (a >= 0 && b >= 0) return {a, b};
  }
  // One term: the one that leaves the smaller residual.
  const double a = pp > 0 ? pw / pp : 0.0, b = ee > 0 ? ew / ee : 0.0;
  double ra = 0, rb = 0;
  for (const auto& r : m) {
    ra += std::pow(r.row.wall_s - a * r.work.particle_steps(), 2);
    rb += std::pow(r.row.wall_s - b * r.work.element_steps(), 2);
  }
  return ra <= rb ? std::pair{a, 0.0} : std::pair{0.0, b};
}

}  // namespace

double parse_duration(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const std::string unit = end ? std::string(end) : std::string();
  double f = 0.0;
  if (unit.empty() || unit == "s")
    f = 1.0;
  else if (unit == "min" || unit == "m")
    f = 60.0;
  else if (unit == "h")
    f = 3600.0;
  if (end == text.c_str() || f == 0.0 || !std::isfinite(v) || !(v > 0))
    throw InputError("--budget", fmt::format("'{}': expected a positive duration such as 90s, "
                                             "30min or 2h",
                                             text));
  return v * f;
}

Plan make_plan(const PlanOptions& o) {
  const std::string metric = metric_key(o.metric);
  std::vector<Measured> runs;
  std::error_code ec;
  const fs::path dir = o.study_dir / "runs";
  if (fs::is_directory(dir, ec))
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const auto row = read_variant(entry.path());
      if (!row) continue;
      Measured m;
      m.row = *row;
      std::vector<std::string> sets = o.overrides;
      for (const auto& [k, v] : m.row.settings) sets.push_back(k + "=" + v);
      try {
        m.work = sim::estimate_work(sim::load_scene(o.scene, sets));
      } catch (const InputError&) {
        continue;  // a variant of another scene
      }
      runs.push_back(std::move(m));
    }
  std::sort(runs.begin(), runs.end(),
            [](const Measured& a, const Measured& b) { return a.row.id < b.row.id; });
  if (runs.size() < 2)
    throw InputError(o.study_dir.string(),
                     fmt::format("{} finished variant(s) of this scene: --plan needs a study of "
                                 "at least two (hvi study SCENE --vary "
                                 "resolution.sph_spacing_m=... --out {})",
                                 runs.size(), o.study_dir.string()));
  Plan plan;
  plan.runs = runs.size();
  std::tie(plan.s_per_particle_step, plan.s_per_element_step) = fit_cost(runs);

  std::vector<Row> rows;
  for (const auto& r : runs) rows.push_back(r.row);
  plan.resolution_key = resolution_key(rows);
  if (!plan.resolution_key.empty()) {
    const Convergence conv = converge(rows, metric, plan.resolution_key);
    std::vector<double> lx, ly;
    for (const auto& g : conv.groups)
      for (std::size_t k = 0; k < g.rows.size(); ++k)
        if (const auto d = deviation(rows, g.rows[k], metric, conv); d && *d > 0)
          lx.push_back(std::log(g.h[k])), ly.push_back(std::log(*d));
    if (lx.size() >= 2 &&
        *std::max_element(lx.begin(), lx.end()) > *std::min_element(lx.begin(), lx.end())) {
      const auto [p, c] = fit_line(lx, ly);
      plan.order = p, plan.log_coefficient = c;
    }
  }

  const sim::Scene base = sim::load_scene(o.scene, o.overrides);
  for (int k = 4; k >= -6; --k) {
    Candidate c;
    c.scale = std::pow(2.0, 0.5 * k);
    c.sph_spacing_m = base.resolution.sph_spacing_m * c.scale;
    c.fe_size_m = base.resolution.fe_size_m * c.scale;
    std::vector<std::string> sets = o.overrides;
    sets.push_back(fmt::format("resolution.sph_spacing_m={:.6g}", c.sph_spacing_m));
    sets.push_back(fmt::format("resolution.fe_size_m={:.6g}", c.fe_size_m));
    sim::WorkEstimate w;
    try {
      w = sim::estimate_work(sim::load_scene(o.scene, sets));
    } catch (const InputError&) {
      continue;  // a spacing the scene refuses
    }
    c.particles = w.particles, c.elements = w.elements, c.steps = w.steps;
    c.wall_s =
        plan.s_per_particle_step * w.particle_steps() + plan.s_per_element_step * w.element_steps();
    if (plan.order) {
      const double h =
          plan.resolution_key == "resolution.fe_size_m" ? c.fe_size_m : c.sph_spacing_m;
      c.deviation = std::exp(*plan.log_coefficient + *plan.order * std::log(h));
    }
    c.fits = c.wall_s <= o.budget_s;
    plan.candidates.push_back(c);
    if (c.fits) plan.chosen = plan.candidates.size() - 1;
  }
  return plan;
}

}  // namespace hvi::study
