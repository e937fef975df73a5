// Morlet scalogram cost: 10,000 samples x 300 frequencies, double precision,
// normalised (DESIGN.md target: < 9 ms on one core; fCWT ~13 ms here).
// Args: {path (0 fast, 1 reference), threads, band (0: 10 kHz-2 MHz log,
//        1: 1 kHz-5 MHz log = Nyquist, 2: 10 kHz-2 MHz linear), measure plans}.
// Sampling 10 MHz. The scalogram's storage is reused between iterations (as
// `hvi analyze` does across traces); BM_MorletAllocating includes allocation.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "dsp/morlet.hpp"

namespace {

constexpr double kDt = 1e-7;

std::vector<double> signal(std::size_t n) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 0.1);
  std::vector<double> x(n);
  const double pi = std::numbers::pi;
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) * kDt, tb = t - 0.3e-3;
    x[j] = g(rng) + std::exp(-tb * tb / (2 * 15e-6 * 15e-6)) * std::cos(2 * pi * 250e3 * tb) +
           0.3 * std::cos(2 * pi * (50e3 * t + 0.5 * 1e9 * t * t));
  }
  return x;
}

hvi::dsp::MorletOptions options(const benchmark::State& st) {
  hvi::dsp::MorletOptions o;
  o.n_freq = 300;
  o.band_limited = st.range(0) == 0;
  o.threads = static_cast<int>(st.range(1));
  switch (st.range(2)) {
    case 1:
      o.f_min_hz = 1e3;
      o.f_max_hz = 5e6;
      break;
    case 2:
      o.f_min_hz = 10e3;
      o.f_max_hz = 2e6;
      o.log_spacing = false;
      break;
    default:
      o.f_min_hz = 10e3;
      o.f_max_hz = 2e6;
  }
  o.measure_plans = st.range(3) != 0;
  return o;
}

void BM_Morlet(benchmark::State& st) {
  const std::size_t n = 10000;
  const auto x = signal(n);
  hvi::dsp::MorletTransform tr(n, kDt, options(st));
  hvi::dsp::Scalogram s;
  tr.compute(x, s);
  for (auto _ : st) {
    tr.compute(x, s);
    benchmark::DoNotOptimize(s.magnitude.data());
    benchmark::ClobberMemory();
  }
  std::size_t work = 0;
  for (std::size_t i = 0; i < s.n_freq(); ++i) work += tr.row_length(i);
  st.counters["ifft_points_per_N"] =
      static_cast<double>(work) / static_cast<double>(tr.fft_length());
}
BENCHMARK(BM_Morlet)
    ->ArgNames({"ref", "threads", "band", "measure"})
    ->Args({0, 1, 0, 0})
    ->Args({0, 2, 0, 0})
    ->Args({0, 1, 0, 1})
    ->Args({0, 2, 0, 1})
    ->Args({0, 1, 1, 0})
    ->Args({0, 1, 2, 0})
    ->Args({1, 1, 0, 0})
    ->Args({1, 2, 0, 0})
    ->Args({1, 1, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_MorletAllocating(benchmark::State& st) {
  const std::size_t n = 10000;
  const auto x = signal(n);
  hvi::dsp::MorletTransform tr(n, kDt, options(st));
  for (auto _ : st) {
    auto s = tr.compute(x);
    benchmark::DoNotOptimize(s.magnitude.data());
  }
}
BENCHMARK(BM_MorletAllocating)->Args({0, 1, 0, 0})->Unit(benchmark::kMillisecond)->UseRealTime();

// Set-up cost (plans, filters, buffers).
void BM_MorletSetup(benchmark::State& st) {
  for (auto _ : st) {
    hvi::dsp::MorletTransform tr(10000, kDt, options(st));
    benchmark::DoNotOptimize(&tr);
  }
}
BENCHMARK(BM_MorletSetup)->Args({0, 1, 0, 0})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
