#pragma once
// Why: `hvi study` runs a scene over a grid of settings and shows what accuracy costs. Each
// variant is a child `hvi run` (or `hvi simulate`) process: the children share nothing, so
// several run side by side on one machine (--jobs), a variant that fails (a value the scene
// refuses, an unstable run) is a row with its reason instead of the end of the study, and a
// study stopped halfway resumes where it stopped.
//
// Contract: run_study(options) validates every variant's scene (and its work bounds, unless
// force) before the first run: a bad key or value is an InputError naming it, and nothing runs.
// Variant vNNN runs into OUT/runs/vNNN with `--set` for its settings; a variant whose
// OUT/runs/vNNN/variant.json says done, and whose summary.json is there, is read, not run again;
// one it says interrupted, with the same settings and a checkpoint.h5, goes on from it
// (--restart), its CPU and wall time the sum of the parts.
// After each variant OUT/study.csv is rewritten (atomically): variant, the varied keys, the
// metric columns (error_m, hole_diameter_m, energy_error and the chosen metric, empty where a
// run has none), cpu_s (the child's CPU time, all threads), wall_s, particles, elements, steps,
// status. At the end OUT/study.png (study/plot.hpp) and OUT/study.json (the convergence fit and
// the Pareto front) are written. When *stop becomes true the running children get SIGINT, the
// finished rows are written, and `interrupted` is set.
// Under mpirun (Options::comm of several ranks) the ranks share the variants: each runs its
// share (--jobs at a time), dealt largest first by estimated work to the least loaded rank, and
// rank 0 writes study.csv as its own variants finish and, once every rank is done, the whole
// table, study.json and study.png from the run directories. The children never see the MPI
// environment (they are serial runs of their own).
#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "par/comm.hpp"
#include "study/analysis.hpp"
#include "study/grid.hpp"

namespace hvi::study {

struct Options {
  std::filesystem::path scene;
  std::vector<std::string> overrides;  // --set, applied before the variant's settings
  std::vector<Vary> varies;
  std::string metric = "error_m";
  std::filesystem::path out;
  std::filesystem::path exe;   // the hvi binary the children run
  bool simulate_only = false;  // children run `hvi simulate` (no location, no error_m)
  int jobs = 1;
  int threads = 0;  // per child; 0: the machine's cores shared among the jobs
  bool force = false;
  bool progress = true;
  const std::atomic<bool>* stop = nullptr;
  par::Comm comm;  // the ranks that share the variants (one: this process runs them all)
};

struct Summary {
  std::vector<Row> rows;
  Convergence convergence;
  std::vector<std::size_t> pareto;  // row indices
  std::size_t ran = 0, reused = 0, failed = 0;
  bool interrupted = false;
};

// The columns every study.csv carries, before the chosen metric when it is another.
inline const std::vector<std::string> kMetricColumns = {"error_m", "hole_diameter_m",
                                                        "energy_error"};
// "hole" -> "hole_diameter_m"; any other name is a summary.json number as it stands: a top-level
// key, gauges.<id>.<key> (e.g. gauges.g8.arrival_s) or location.<key> (e.g. location.sigma_y_m).
std::string metric_key(const std::string& metric);

Summary run_study(const Options& options);

// The finished variant in a run directory (variant.json says done, summary.json is whole and
// not interrupted), else nullopt. Its settings are the ones variant.json recorded.
std::optional<Row> read_variant(const std::filesystem::path& dir);

// study.csv, study.json and study.png for rows (what run_study writes after each variant and
// at the end).
void write_table(const std::filesystem::path& path, const std::vector<Row>& rows,
                 const std::vector<Vary>& varies, const std::string& metric);
void write_report(const std::filesystem::path& out, const Summary& summary,
                  const std::string& metric);

}  // namespace hvi::study
