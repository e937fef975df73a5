#pragma once
// Why: before a long run a user wants to know which resolution a time budget buys and what
// accuracy to expect from it. Both come from a finished study of the same scene on this
// machine: its runs give the cost model, its convergence fit the error model.
//
// Contract: make_plan reads the finished variants of a study directory (runs/*/variant.json and
// summary.json, as run_study left them) and fits, by least squares,
//   wall_s = a P + b E,   P = particles x SPH steps and E = elements x FE steps of
//   sim::estimate_work
// for the variant's scene (a and b >= 0; one term alone when the two cannot be told apart), and,
// over the study's resolution key h, log(dev) = p log h + c (dev: analysis.hpp's deviation). The
// candidates are the scene with resolution.sph_spacing_m and resolution.fe_size_m both scaled by
// 2^(k/2), k = -6..4 (those the scene accepts); each gets its estimated work, predicted wall time
// and predicted deviation. `chosen` is the finest candidate whose predicted wall time fits the
// budget. InputError when the directory holds fewer than two finished variants.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hvi::study {

struct PlanOptions {
  std::filesystem::path scene;
  std::vector<std::string> overrides;
  std::filesystem::path study_dir;
  std::string metric = "error_m";
  double budget_s = 0.0;
};

struct Candidate {
  double scale = 1.0;  // of the scene's spacing and element size
  double sph_spacing_m = 0.0, fe_size_m = 0.0;
  double particles = 0.0, elements = 0.0, steps = 0.0;  // sim::estimate_work
  double wall_s = 0.0;                                  // predicted
  std::optional<double> deviation;                      // predicted
  bool fits = false;
};

struct Plan {
  double s_per_particle_step = 0.0, s_per_element_step = 0.0;
  std::size_t runs = 0;  // finished variants the models rest on
  std::string resolution_key;
  std::optional<double> order, log_coefficient;  // deviation = exp(c) h^order
  std::vector<Candidate> candidates;
  std::optional<std::size_t> chosen;
};

// "30min", "2h", "90s", "1.5h" or plain seconds; InputError naming --budget otherwise.
double parse_duration(const std::string& text);
Plan make_plan(const PlanOptions& options);

}  // namespace hvi::study
