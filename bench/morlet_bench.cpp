// Morlet scalogram cost: 10,000 samples x 300 frequencies, double precision,
// normalised (DESIGN.md target: < 9 ms on one core; fCWT ~13 ms here).
// Args: {path (0 fast, 1 reference), threads, band (0: 10 kHz-2 MHz log,
//        1: 1 kHz-5 MHz log = Nyquist, 2: 10 kHz-2 MHz linear), measure plans}.
// Sampling 10 MHz. The scalogram's storage is reused between iterations (as
// `hvi analyze` does across traces); BM_MorletAllocating includes allocation.
#include <benchmark/benchmark.h>

#include <algorithm>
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

// Accuracy against cost for docs/scalogram.md. A linear chirp 50 kHz -> 1 MHz
// over the record; ridge_err = max relative error of the ridge frequency
// (log-parabolic peak per column) against f(t) over columns at least 4
// scales from both ends; vs_ref = max |fast - reference| / max |reference|.
// Args: {n_samples, n_freq, ref (0 fast, 1 reference), threads}.
void BM_MorletAccuracy(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  hvi::dsp::MorletOptions o;
  o.f_min_hz = 20e3;
  o.f_max_hz = 2e6;
  o.n_freq = static_cast<std::size_t>(st.range(1));
  o.band_limited = st.range(2) == 0;
  o.threads = static_cast<int>(st.range(3));
  const double pi = std::numbers::pi;
  const double T = static_cast<double>(n) * kDt, f1 = 50e3, f2 = 1e6;
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) * kDt;
    x[j] = std::cos(2 * pi * (f1 * t + 0.5 * (f2 - f1) / T * t * t));
  }
  hvi::dsp::MorletTransform tr(n, kDt, o);
  hvi::dsp::Scalogram s;
  tr.compute(x, s);
  for (auto _ : st) {
    tr.compute(x, s);
    benchmark::DoNotOptimize(s.magnitude.data());
    benchmark::ClobberMemory();
  }
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = s.time_s(k), fi = f1 + (f2 - f1) * t / T;
    const double sc = o.omega0 / (2 * pi * fi);
    if (t < 4 * sc || T - t < 4 * sc) continue;
    std::size_t ip = 0;
    for (std::size_t i = 1; i < s.n_freq(); ++i)
      if (s.at(i, k) > s.at(ip, k)) ip = i;
    double fr = s.f_hz[ip];
    if (ip > 0 && ip + 1 < s.n_freq()) {
      const double a = s.at(ip - 1, k), b = s.at(ip, k), c = s.at(ip + 1, k);
      const double den = a - 2 * b + c;
      if (den < 0) fr *= std::exp(0.5 * (a - c) / den * std::log(s.f_hz[ip + 1] / s.f_hz[ip]));
    }
    worst = std::max(worst, std::abs(fr - fi) / fi);
  }
  st.counters["ridge_err"] = worst;
  if (o.band_limited) {
    auto oref = o;
    oref.band_limited = false;
    const auto ref = hvi::dsp::scalogram(x, kDt, oref);
    double err = 0.0, top = 0.0;
    for (std::size_t i = 0; i < ref.magnitude.size(); ++i) {
      top = std::max(top, ref.magnitude[i]);
      err = std::max(err, std::abs(ref.magnitude[i] - s.magnitude[i]));
    }
    st.counters["vs_ref"] = err / top;
  }
  // Frequency-grid effect alone: a steady 333.3 kHz tone, ridge by argmax
  // (grid quantisation) and by log-parabolic interpolation.
  for (std::size_t j = 0; j < n; ++j)
    x[j] = std::cos(2 * pi * 333.3e3 * static_cast<double>(j) * kDt);
  const auto st_tone = hvi::dsp::scalogram(x, kDt, o);
  const std::size_t kc = n / 2;
  std::size_t ip = 0;
  for (std::size_t i = 1; i < st_tone.n_freq(); ++i)
    if (st_tone.at(i, kc) > st_tone.at(ip, kc)) ip = i;
  st.counters["tone_argmax_err"] = std::abs(st_tone.f_hz[ip] - 333.3e3) / 333.3e3;
  {
    const double a = st_tone.at(ip - 1, kc), b = st_tone.at(ip, kc), c = st_tone.at(ip + 1, kc);
    const double den = a - 2 * b + c;
    const double fr =
        st_tone.f_hz[ip] *
        std::exp(0.5 * (a - c) / den * std::log(st_tone.f_hz[ip + 1] / st_tone.f_hz[ip]));
    st.counters["tone_interp_err"] = std::abs(fr - 333.3e3) / 333.3e3;
  }
}
BENCHMARK(BM_MorletAccuracy)
    ->ArgNames({"n", "nf", "ref", "threads"})
    ->Args({10000, 50, 0, 1})
    ->Args({10000, 100, 0, 1})
    ->Args({10000, 300, 0, 1})
    ->Args({10000, 1000, 0, 1})
    ->Args({10000, 300, 1, 1})
    ->Args({10000, 300, 0, 2})
    ->Args({10000, 300, 1, 2})
    ->Args({1000, 300, 0, 1})
    ->Args({100000, 300, 0, 1})
    ->Args({100000, 300, 0, 2})
    ->Args({100000, 300, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
