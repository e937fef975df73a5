#pragma once
// Why: a table of runs answers "what does accuracy cost" only once it is read: which runs are
// worth their CPU time (the Pareto front), how fast the metric converges with the spacing (the
// observed order), and what the converged value is (Richardson extrapolation), so that the
// deviation of each run from it is its discretisation error.
//
// Contract (all pure functions of the finished rows):
// - pareto_front: the rows no other row beats on both CPU time and plotted value (both lower or
//   equal, one strictly), ascending in CPU time.
// - converge: for one resolution key h (a numeric --vary of resolution.*), the rows grouped by
//   every other varied key. In a group of at least two spacings:
//   * an error metric (its exact value is 0: error_m, energy_error, ...) gets the least-squares
//     order p of log|m| = p log h + c (the reference is 0);
//   * any other metric, with at least three spacings in a constant ratio r (within 2 %) on the
//     finest three h1 < h2 < h3: p = ln((f3 - f2) / (f2 - f1)) / ln r and the Richardson value
//     f* = f1 + (f1 - f2) / (r^p - 1), when the differences keep their sign (monotone
//     convergence) and 0 < p < 10; otherwise `converging` is false and no reference is claimed.
// - deviation: what the plot shows for a row: |m| for an error metric, |m - f*| where the
//   row's group has a reference, else m itself.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hvi::study {

struct Row {
  std::string id;
  std::vector<std::pair<std::string, std::string>> settings;
  std::map<std::string, double> metrics;  // summary.json numbers (error_m, hole_diameter_m, ...)
  double cpu_s = 0.0, wall_s = 0.0;
  double particles = 0.0, elements = 0.0, steps = 0.0;
  std::string status = "pending";  // "done", "failed: ...", "interrupted", "pending"
  bool done() const { return status == "done"; }
};

// error_m, energy_error, *_error: metrics whose exact value is zero.
bool is_error_metric(const std::string& metric);

struct Group {
  std::vector<std::pair<std::string, std::string>> fixed;  // the other varied keys
  std::vector<std::size_t> rows;                           // indices, ascending in h
  std::vector<double> h;
  std::optional<double> order;      // observed order of convergence
  std::optional<double> reference;  // extrapolated value (0 for an error metric)
  bool converging = false;
  std::string note;  // why there is no order or reference
  std::string label() const;
};

struct Convergence {
  std::string key;  // the resolution key, empty if the study varies none
  std::vector<Group> groups;
};

// resolution.sph_spacing_m when it is varied (positive numbers, at least two values), else the
// first such resolution.* key of the first row, else empty.
std::string resolution_key(const std::vector<Row>& rows);
Convergence converge(const std::vector<Row>& rows, const std::string& metric,
                     const std::string& key);
// The plotted value of row i (above), nullopt when the row lacks the metric.
std::optional<double> deviation(const std::vector<Row>& rows, std::size_t i,
                                const std::string& metric, const Convergence& conv);
std::vector<std::size_t> pareto_front(const std::vector<double>& cpu,
                                      const std::vector<double>& value);

// Least-squares slope and intercept of y = p x + c (x, y same size >= 2, x not all equal).
std::pair<double, double> fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace hvi::study
