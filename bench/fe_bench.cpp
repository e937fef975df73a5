// Hex FE far field: element-steps per second of Solver::advance (linear
// elastic, incompatible-mode bricks, 4 through a 2 mm plate) on 1 and 2 threads.
// Target (DESIGN.md): >= 2e7 element-steps/s per core.
#include <benchmark/benchmark.h>

#include "core/material.hpp"
#include "sim/fe/solver.hpp"

namespace {

hvi::sim::Scene plate(double size_y, double size_z) {
  hvi::sim::Scene s;
  s.target.material = hvi::load_material("al2024");
  s.target.size_y_m = size_y;
  s.target.size_z_m = size_z;
  s.target.thickness_m = 2e-3;
  s.resolution.fe_size_m = 0.5e-3;
  s.physics.near_field = hvi::sim::NearField::none;
  s.physics.symmetry_y = true;
  s.force.enabled = true;
  s.force.amplitude_n = 10.0;
  s.force.duration_s = 2e-6;
  s.time.end_s = 1e-4;
  return s;
}

void BM_FeAdvance(benchmark::State& state) {
  hvi::sim::fe::Options o;
  o.threads = static_cast<int>(state.range(0));
  // 4 x 100 x 400 = 160,000 elements (a 100 mm x 200 mm half plate at 0.5 mm).
  hvi::sim::fe::Solver s(plate(0.1, 0.2), o);
  const double dt = s.stable_dt();
  for (auto _ : state) s.advance(dt);
  state.counters["elements"] = static_cast<double>(s.elements());
  state.counters["element_steps_per_s"] = benchmark::Counter(
      static_cast<double>(s.elements()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FeAdvance)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// A plate small enough to stay in cache (4 x 40 x 80 = 12,800 elements): the
// kernel's arithmetic rate without the memory traffic of a large grid.
void BM_FeAdvanceInCache(benchmark::State& state) {
  hvi::sim::fe::Options o;
  o.threads = 1;
  hvi::sim::fe::Solver s(plate(0.02, 0.04), o);
  const double dt = s.stable_dt();
  for (auto _ : state) s.advance(dt);
  state.counters["element_steps_per_s"] = benchmark::Counter(
      static_cast<double>(s.elements()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FeAdvanceInCache)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
