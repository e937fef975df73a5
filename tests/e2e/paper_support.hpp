#pragma once
// Shared by the paper checks (paper_test.cpp, paper_heavy_test.cpp): run
// `hvi run` on a scene with --set overrides and read back what it wrote, and
// the arrival measures the checks use.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io.hpp"
#include "core/types.hpp"
#include "dsp/pickers.hpp"

namespace hvi::paper_test {

namespace fs = std::filesystem;

struct HviRun {
  std::string name;
  nlohmann::json summary;  // null when the command failed (a test failure is recorded)
  TraceSet traces;
  nlohmann::json analysis, location;  // analysis/analysis.json, location.json
  std::vector<Arrival> arrivals;      // arrivals.csv
};

// `hvi run SCENE --set ... --quiet --no-scalograms --out <tmp>`; the output
// directory is removed after reading what the checks use.
inline HviRun hvi_run(const std::string& name, const std::string& scene,
                      const std::vector<std::string>& sets, const std::string& extra = "") {
  const fs::path dir =
      fs::temp_directory_path() / ("hvi_paper_" + name + "." + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string log = dir.string() + ".log";
  std::string cmd = std::string(HVI_EXE) + " run " + scene;
  for (const auto& s : sets) cmd += " --set '" + s + "'";
  cmd += " --quiet --no-scalograms " + extra + " --out " + dir.string() + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  HviRun r;
  r.name = name;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ADD_FAILURE() << cmd << "\n" << text;
    fs::remove_all(dir);
    fs::remove(log);
    return r;
  }
  std::ifstream js(dir / "summary.json");
  r.summary = nlohmann::json::parse(js);
  r.traces = io::read_traces(dir / "traces.csv");
  std::ifstream an(dir / "analysis" / "analysis.json");
  r.analysis = nlohmann::json::parse(an);
  std::ifstream loc(dir / "location.json");
  r.location = nlohmann::json::parse(loc);
  r.arrivals = io::read_arrivals(dir / "arrivals.csv");
  fs::remove_all(dir);
  fs::remove(log);
  return r;
}

inline std::string scene_path(const std::string& name) {
  return std::string(HVI_DATA_DIR) + "/scenes/" + name + ".toml";
}

inline const nlohmann::json& gauge(const HviRun& r, const std::string& id) {
  for (const auto& g : r.summary.at("gauges"))
    if (g.at("id") == id) return g;
  throw std::runtime_error("no gauge " + id);
}

// The S0 first-arrival pick of the pipeline (AIC on the S0 half, screened) of
// the two-face gauge id; NaN without a pick.
inline double s0_pick(const HviRun& r, const std::string& id) {
  TraceSet one;
  one.t0_s = r.traces.t0_s;
  one.dt_s = r.traces.dt_s;
  for (const auto& t : r.traces.traces)
    if (t.id == id + ".top" || t.id == id + ".bottom") one.traces.push_back(t);
  dsp::PickOptions o;
  o.method = dsp::PickMethod::aic;
  o.screen_s0 = true;
  const auto a = dsp::pick_arrivals(one, o);
  if (a.size() != 1 || !a[0].arrival_s) return NAN;
  return *a[0].arrival_s;
}

// First time |x| reaches frac of its maximum, linearly interpolated between samples.
inline double onset_s(const std::vector<double>& x, double t0, double dt, double frac) {
  double peak = 0.0;
  for (double v : x) peak = std::max(peak, std::abs(v));
  const double level = frac * peak;
  for (std::size_t k = 1; k < x.size(); ++k)
    if (std::abs(x[k]) >= level) {
      const double a = std::abs(x[k - 1]), b = std::abs(x[k]);
      return t0 + dt * (static_cast<double>(k - 1) + (level - a) / (b - a));
    }
  return NAN;
}

inline double peak_abs(const std::vector<double>& x) {
  double p = 0.0;
  for (double v : x) p = std::max(p, std::abs(v));
  return p;
}

}  // namespace hvi::paper_test
