// Benchmarks of the locate kernels at DESIGN.md's target sizes: the delay-and-sum
// image (1000 x 1000 pixels, 8 sensors = 28 pairs, one core; target < 50 ms) and
// the Ceres refinement (8 sensors; target < 5 ms).
#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "locate/delay_and_sum.hpp"
#include "locate/locator.hpp"
#include "locate/refine.hpp"

namespace {

using namespace hvi::locate;

constexpr double kSpeed = 5300.0;

std::vector<Observation> ring(int n, double ys, double zs, double noise_s, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_s);
  std::vector<Observation> obs;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n + 0.3;
    Observation o;
    o.id = fmt::format("s{}", i);
    o.y_m = 0.15 * std::cos(a);
    o.z_m = 0.15 * std::sin(a);
    o.arrival_s = 10e-6 + std::hypot(ys - o.y_m, zs - o.z_m) / kSpeed + noise(rng);
    o.sigma_s = std::max(noise_s, 1e-8);
    obs.push_back(o);
  }
  return obs;
}

void BM_Image(benchmark::State& state) {
  const int pixels = static_cast<int>(state.range(0));
  const int sensors = static_cast<int>(state.range(1));
  const Fusion fusion = state.range(2) == 0 ? Fusion::sum : Fusion::product;
  const auto obs = ring(sensors, 0.031, -0.017, 0.2e-6, 1);
  const Grid g = make_grid({-0.2, 0.2, -0.2, 0.2}, 0.4 / pixels);
  const DistanceMaps maps(g, obs);
  ImageOptions io;
  io.speed_m_s = kSpeed;
  io.fusion = fusion;
  io.threads = 1;
  for (auto _ : state) {
    Image img = delay_and_sum(maps, obs, io);
    benchmark::DoNotOptimize(img.values.data());
  }
  state.counters["pixel_pairs_per_s"] = benchmark::Counter(
      static_cast<double>(g.size()) * sensors * (sensors - 1) / 2, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Image)
    ->Args({1000, 8, 0})
    ->Args({1000, 8, 1})
    ->Args({500, 8, 0})
    ->Args({1000, 4, 0})
    ->Unit(benchmark::kMillisecond);

// Distance maps plus image: the cost of one image from scratch.
void BM_ImageWithMaps(benchmark::State& state) {
  const auto obs = ring(8, 0.031, -0.017, 0.2e-6, 1);
  const Grid g = make_grid({-0.2, 0.2, -0.2, 0.2}, 0.4 / 1000);
  ImageOptions io;
  io.speed_m_s = kSpeed;
  io.threads = 1;
  omp_set_num_threads(1);
  for (auto _ : state) {
    const DistanceMaps maps(g, obs);
    Image img = delay_and_sum(maps, obs, io);
    benchmark::DoNotOptimize(img.values.data());
  }
}
BENCHMARK(BM_ImageWithMaps)->Unit(benchmark::kMillisecond);

void BM_Refine(benchmark::State& state) {
  const auto obs = ring(static_cast<int>(state.range(0)), 0.031, -0.017, 0.2e-6, 2);
  RefineOptions ro;
  ro.speed_m_s = kSpeed;
  ro.estimate_speed = state.range(1) != 0;
  for (auto _ : state) {
    RefineSummary s = refine(obs, {0.03, -0.015}, ro, true);
    benchmark::DoNotOptimize(s.y_m);
  }
}
BENCHMARK(BM_Refine)->Args({8, 0})->Args({8, 1})->Args({4, 0})->Unit(benchmark::kMillisecond);

// The whole locate() on the paper's four sensors, default settings.
void BM_LocatePaper(benchmark::State& state) {
  std::vector<hvi::Sensor> sensors = {
      {"P1", 0.0, 0.150}, {"P2", -0.127, 0.127}, {"P3", -0.120, 0.0}, {"P4", 0.180, 0.0}};
  std::vector<hvi::Arrival> arrivals;
  for (const auto& s : sensors)
    arrivals.push_back({s.id, 2e-6 + std::hypot(0.02 - s.y_m, 0.05 - s.z_m) / kSpeed, 1.0});
  Options opt;
  opt.speed_m_s = kSpeed;
  opt.threads = 1;
  for (auto _ : state) {
    Summary s = locate(sensors, arrivals, opt);
    benchmark::DoNotOptimize(s.y_m);
  }
}
BENCHMARK(BM_LocatePaper)->Unit(benchmark::kMillisecond);

}  // namespace
