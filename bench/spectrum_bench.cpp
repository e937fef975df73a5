// Spectrum cost (Hann window, detrend, r2c FFT planned once) for trace lengths
// from 1e4 to 1e7 samples, and the one-off spectrum() including planning.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "dsp/spectrum.hpp"

namespace {

std::vector<double> noise(std::size_t n) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  for (auto& v : x) v = g(rng);
  return x;
}

void BM_SpectrumAnalyzer(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const auto x = noise(n);
  const hvi::dsp::SpectrumAnalyzer an(n, 1e-7);
  for (auto _ : st) {
    auto s = an.compute(x);
    benchmark::DoNotOptimize(s.amplitude.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * st.range(0));
}
BENCHMARK(BM_SpectrumAnalyzer)
    ->Arg(10000)
    ->Arg(1000000)
    ->Arg(10000000)
    ->Unit(benchmark::kMillisecond);

void BM_SpectrumOneOff(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const auto x = noise(n);
  for (auto _ : st) {
    auto s = hvi::dsp::spectrum(x, 1e-7);
    benchmark::DoNotOptimize(s.amplitude.data());
  }
}
BENCHMARK(BM_SpectrumOneOff)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
