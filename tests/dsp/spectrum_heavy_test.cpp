// Long-trace study for dsp/spectrum (label "heavy"): a 1e7-sample record
// (1 s at 10 MHz) stays finite, keeps Parseval and finds its line.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "dsp/spectrum.hpp"

namespace {

TEST(SpectrumHeavy, TenMillionSamples) {
  const std::size_t n = 10000000;
  const double dt = 1e-7;
  std::mt19937_64 rng(21);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  double e_time = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    x[j] = g(rng) + 0.1 * std::cos(2.0 * std::numbers::pi * 31.25e3 * static_cast<double>(j) * dt);
    e_time += x[j] * x[j] * dt;
  }
  hvi::dsp::SpectrumOptions o;
  o.window = hvi::dsp::Window::rectangular;
  o.detrend = false;
  const auto s = hvi::dsp::spectrum(x, dt, o);
  ASSERT_EQ(s.f_hz.size(), n / 2 + 1);
  double e = 0.0;
  for (double v : s.energy) {
    ASSERT_TRUE(std::isfinite(v));
    e += v;
  }
  EXPECT_NEAR(e * s.df_hz, e_time, 1e-9 * e_time);
  EXPECT_NEAR(hvi::dsp::peak_frequency_hz(s), 31.25e3, s.df_hz);
  EXPECT_NEAR(s.amplitude[31250], 0.1, 0.01);  // on bin; noise floor ~ 2/sqrt(n) ~ 6e-4
}

}  // namespace
