// Cost of the Rayleigh-Lamb solver, and what the sampling density buys: each
// BM_RayleighLamb run reports, besides its time, the error of the interpolated
// group velocity (DispersionCurves::group_velocity) against direct roots at 997
// off-grid frequencies, away from onsets (>= 20 kHz above a cut-off/ZGV) and
// near them. Plate: Al 2024, d = 2 mm, S0 S1 S2 A0 A1 A2, 1 kHz .. 2 MHz.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "dsp/dispersion.hpp"

namespace {

const hvi::dsp::PlateElastic kAl{6531.0, 3205.0, 0.002};

struct Errors {
  double far_max = 0.0;  // max |cg_interp / cg_exact - 1|, >= 20 kHz above onset
  double far_rms = 0.0;
  double near_max = 0.0;    // max |cg_interp - cg_exact| / cT within 20 kHz of an onset
  double cp_far_max = 0.0;  // max |cp_interp / cp_exact - 1|, >= 20 kHz above onset
};

Errors interpolation_errors(const hvi::dsp::DispersionCurves& c) {
  Errors e;
  double sum = 0.0;
  int n = 0;
  const std::vector<std::string> modes = c.modes();
  for (int i = 0; i < 997; ++i) {
    const double f = 1.5e3 + (2e6 - 3e3) * (i + 0.37) / 997.0;
    // lamb_roots lists each mode by decreasing k: its first root is the forward
    // one, the root rayleigh_lamb reports.
    std::vector<std::string> seen;
    for (const hvi::dsp::LambRoot& r : hvi::dsp::lamb_roots(kAl, f)) {
      if (std::find(seen.begin(), seen.end(), r.mode) != seen.end()) continue;
      seen.push_back(r.mode);
      if (std::find(modes.begin(), modes.end(), r.mode) == modes.end()) continue;
      const double cg = c.group_velocity(r.mode, f);
      if (!std::isfinite(cg)) continue;
      if (f > c.onset_hz(r.mode) + 2e4) {
        const double err = std::abs(cg / r.group_m_s - 1.0);
        e.far_max = std::max(e.far_max, err);
        e.cp_far_max =
            std::max(e.cp_far_max, std::abs(c.phase_velocity(r.mode, f) / r.phase_m_s - 1.0));
        sum += err * err;
        ++n;
      } else {
        e.near_max = std::max(e.near_max, std::abs(cg - r.group_m_s) / kAl.ct_m_s);
      }
    }
  }
  e.far_rms = n > 0 ? std::sqrt(sum / n) : 0.0;
  return e;
}

void BM_RayleighLamb(benchmark::State& state) {
  hvi::dsp::DispersionOptions o;
  o.n_freq = static_cast<std::size_t>(state.range(0));
  hvi::dsp::DispersionCurves c;
  for (auto _ : state) {
    c = hvi::dsp::rayleigh_lamb(kAl, o);
    benchmark::DoNotOptimize(c);
  }
  const Errors e = interpolation_errors(c);
  state.counters["points"] = static_cast<double>(c.points().size());
  state.counters["cg_err_far_max"] = e.far_max;
  state.counters["cg_err_far_rms"] = e.far_rms;
  state.counters["cg_err_near_max_over_cT"] = e.near_max;
  state.counters["cp_err_far_max"] = e.cp_far_max;
}
BENCHMARK(BM_RayleighLamb)->Arg(100)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_LambRootsOneFrequency(benchmark::State& state) {
  const double f = static_cast<double>(state.range(0)) * 1e3;
  for (auto _ : state) benchmark::DoNotOptimize(hvi::dsp::lamb_roots(kAl, f));
  state.counters["roots"] = static_cast<double>(hvi::dsp::lamb_roots(kAl, f).size());
}
BENCHMARK(BM_LambRootsOneFrequency)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(20000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
