// The coupled SPH-FE step of the default scene (sim/run_model.hpp), single-rate against FE
// sub-cycling (time.fe_subcycling, docs/tie.md): one iteration advances the model by 0.1 us
// of simulated time, from 1 us into the impact. Argument 0: 0 single-rate, 1 sub-cycled;
// argument 1: threads. The counter sim_us_per_cpu_s is simulated microseconds per second of
// process CPU time (all threads), which stays meaningful on a shared, loaded machine.
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <string>

#include "sim/run_model.hpp"
#include "sim/scene.hpp"

namespace {

double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void BM_CoupledStep(benchmark::State& state) {
  const bool sub = state.range(0) != 0;
  const hvi::sim::Scene scene = hvi::sim::load_scene(
      std::filesystem::path(HVI_DATA_DIR) / "scenes" / "default.toml",
      {std::string("time.fe_subcycling=") + (sub ? "true" : "false"), "time.end_s=1e-3"});
  hvi::sim::RunModel model(scene, static_cast<int>(state.range(1)));
  auto advance_to = [&](double t) {
    while (model.time() < t) model.advance(std::min(model.stable_dt(), t - model.time()));
  };
  advance_to(1e-6);
  const double c0 = process_cpu_s();
  double t = model.time();
  for (auto _ : state) advance_to(t += 1e-7);
  const double cpu = process_cpu_s() - c0;
  const double simulated_us = 0.1 * static_cast<double>(state.iterations());
  state.counters["sim_us_per_cpu_s"] = cpu > 0 ? simulated_us / cpu : 0.0;
  state.counters["fe_steps"] = static_cast<double>(model.fe->steps());
  state.counters["sph_steps"] = static_cast<double>(model.sph->steps());
}
BENCHMARK(BM_CoupledStep)
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond);

}  // namespace
