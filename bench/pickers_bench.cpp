// Time per pick for each method on a 100 us / 10 MHz record (1000 samples) and
// a 1e6-sample record (dsp/pickers.hpp). Accuracy is in tests/dsp/pickers_heavy_test.cpp.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "dsp/pickers.hpp"
#include "dsp/synthetic.hpp"

namespace {

std::vector<double> record(std::size_t n) {
  hvi::dsp::LambSignalOptions o;
  o.distance_m = 0.15;
  o.snr_db = 30.0;
  const auto sig = hvi::dsp::synthesize_lamb(o);
  std::vector<double> x(n, 0.0);
  std::mt19937_64 rng(1);
  hvi::dsp::add_white_noise(x, sig.noise_rms, rng);
  const std::size_t at = n - sig.noisy.size();
  for (std::size_t k = 0; k < sig.noisy.size(); ++k) x[at + k] = sig.noisy[k];
  return x;
}

void BM_Pick(benchmark::State& state) {
  const auto x = record(static_cast<std::size_t>(state.range(1)));
  hvi::dsp::PickOptions o;
  o.method = static_cast<hvi::dsp::PickMethod>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(hvi::dsp::pick_arrival(x, 0.0, 1e-7, o));
  state.SetLabel(hvi::dsp::to_string(o.method));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(1));
}
BENCHMARK(BM_Pick)->ArgsProduct({{0, 1, 2, 3}, {1000, 1000000}})->Unit(benchmark::kMicrosecond);

}  // namespace
