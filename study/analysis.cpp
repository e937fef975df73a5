#include "study/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include <fmt/core.h>

namespace hvi::study {

namespace {

std::optional<double> number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<double> value_of(const Row& r, const std::string& key) {
  for (const auto& [k, v] : r.settings)
    if (k == key) return number(v);
  return std::nullopt;
}

std::optional<double> metric_of(const Row& r, const std::string& metric) {
  if (!r.done()) return std::nullopt;
  const auto it = r.metrics.find(metric);
  if (it == r.metrics.end() || !std::isfinite(it->second)) return std::nullopt;
  return it->second;
}

void fit_group(Group& g, const std::vector<Row>& rows, const std::string& metric) {
  std::vector<double> h, f;
  for (std::size_t k = 0; k < g.rows.size(); ++k)
    if (const auto m = metric_of(rows[g.rows[k]], metric)) h.push_back(g.h[k]), f.push_back(*m);
  if (h.size() < 2) {
    g.note = "fewer than two finished spacings";
    return;
  }
  if (is_error_metric(metric)) {
    std::vector<double> lx, ly;
    for (std::size_t k = 0; k < h.size(); ++k)
      if (std::abs(f[k]) > 0) lx.push_back(std::log(h[k])), ly.push_back(std::log(std::abs(f[k])));
    if (lx.size() < 2) {
      g.note = "fewer than two non-zero errors";
      return;
    }
    g.order = fit_line(lx, ly).first;
    g.reference = 0.0;
    g.converging = *g.order > 0;
    if (!g.converging) g.note = "the error does not fall with the spacing";
    return;
  }
  if (h.size() < 3) {
    g.note = "Richardson needs three spacings";
    return;
  }
  const double f1 = f[0], f2 = f[1], f3 = f[2];
  const double r = h[1] / h[0], r2 = h[2] / h[1];
  if (std::abs(r2 / r - 1.0) > 0.02 || !(r > 1.0)) {
    g.note = "the finest three spacings are not in a constant ratio";
    return;
  }
  const double d21 = f2 - f1, d32 = f3 - f2;
  if (d21 == 0.0 || d32 / d21 <= 0.0) {
    g.note = "not monotone in the spacing (no asymptotic range)";
    return;
  }
  const double p = std::log(d32 / d21) / std::log(r);
  if (!(p > 0.0 && p < 10.0)) {
    g.note = fmt::format("observed order {:.2g} outside (0, 10)", p);
    return;
  }
  g.order = p;
  g.reference = f1 + (f1 - f2) / (std::pow(r, p) - 1.0);
  g.converging = true;
}

}  // namespace

bool is_error_metric(const std::string& metric) {
  return metric == "error_m" || metric == "energy_error" ||
         (metric.size() > 6 && metric.compare(metric.size() - 6, 6, "_error") == 0);
}

std::string Group::label() const {
  std::string s;
  for (const auto& [k, v] : fixed) s += (s.empty() ? "" : ", ") + k + "=" + v;
  return s.empty() ? "all" : s;
}

std::string resolution_key(const std::vector<Row>& rows) {
  if (rows.empty()) return {};
  auto varied = [&](const std::string& key) {
    std::vector<double> values;
    for (const auto& r : rows) {
      const auto v = value_of(r, key);
      if (!v || !(*v > 0)) return false;
      values.push_back(*v);
    }
    std::sort(values.begin(), values.end());
    return std::unique(values.begin(), values.end()) - values.begin() >= 2;
  };
  // The particle spacing sets the cost and most of the error of an impact: it comes first.
  if (varied("resolution.sph_spacing_m")) return "resolution.sph_spacing_m";
  for (const auto& [key, unused] : rows.front().settings)
    if (key.rfind("resolution.", 0) == 0 && varied(key)) return key;
  return {};
}

Convergence converge(const std::vector<Row>& rows, const std::string& metric,
                     const std::string& key) {
  Convergence c;
  c.key = key;
  if (key.empty()) return c;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<std::pair<std::string, std::string>> fixed;
    for (const auto& kv : rows[i].settings)
      if (kv.first != key) fixed.push_back(kv);
    auto g = std::find_if(c.groups.begin(), c.groups.end(),
                          [&](const Group& x) { return x.fixed == fixed; });
    if (g == c.groups.end()) {
      c.groups.push_back({});
      g = c.groups.end() - 1;
      g->fixed = fixed;
    }
    g->rows.push_back(i);
    g->h.push_back(*value_of(rows[i], key));
  }
  for (auto& g : c.groups) {
    std::vector<std::size_t> idx(g.rows.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(),
              [&](std::size_t a, std::size_t b) { return g.h[a] < g.h[b]; });
    std::vector<std::size_t> rs;
    std::vector<double> hs;
    for (std::size_t k : idx) rs.push_back(g.rows[k]), hs.push_back(g.h[k]);
    g.rows = rs, g.h = hs;
    fit_group(g, rows, metric);
  }
  return c;
}

std::optional<double> deviation(const std::vector<Row>& rows, std::size_t i,
                                const std::string& metric, const Convergence& conv) {
  const auto m = metric_of(rows[i], metric);
  if (!m) return std::nullopt;
  if (is_error_metric(metric)) return std::abs(*m);
  for (const auto& g : conv.groups)
    if (std::find(g.rows.begin(), g.rows.end(), i) != g.rows.end() && g.reference)
      return std::abs(*m - *g.reference);
  return *m;
}

std::vector<std::size_t> pareto_front(const std::vector<double>& cpu,
                                      const std::vector<double>& value) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    bool beaten = false;
    for (std::size_t j = 0; j < cpu.size() && !beaten; ++j)
      beaten = j != i && cpu[j] <= cpu[i] && value[j] <= value[i] &&
               (cpu[j] < cpu[i] || value[j] < value[i]);
    if (!beaten) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
    return cpu[a] < cpu[b] || (cpu[a] == cpu[b] && a < b);
  });
  return front;
}

std::pair<double, double> fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
    sxx += (x[k] - mx) * (x[k] - mx), sxy += (x[k] - mx) * (y[k] - my);
  const double p = sxx > 0 ? sxy / sxx : 0.0;
  return {p, my - p * mx};
}

}  // namespace hvi::study
