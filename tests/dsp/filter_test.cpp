// Zero-phase Butterworth band-pass: |H|^2 of the 4th-order design, no delay.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "dsp/filter.hpp"

namespace hvi::dsp {
namespace {

double gain(double f_hz, double fs, double lo, double hi) {
  const std::size_t n = 20000;
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k)
    x[k] = std::sin(2.0 * std::numbers::pi * f_hz * static_cast<double>(k) / fs);
  const auto y = bandpass_zero_phase(x, 1.0 / fs, lo, hi);
  double num = 0.0, den = 0.0;  // amplitude ratio in the middle, projected on the input (phase 0)
  for (std::size_t k = n / 4; k < 3 * n / 4; ++k) {
    num += y[k] * x[k];
    den += x[k] * x[k];
  }
  return num / den;
}

// Analytic: forward-backward Butterworth, |H|^2 = 1 / (1 + (f/hi)^8) / (1 + (lo/f)^8).
TEST(BandPass, MagnitudeIsTheSquaredButterworthAndThePhaseIsZero) {
  const double fs = 5e6, lo = 50e3, hi = 500e3;
  for (double f : {20e3, 50e3, 100e3, 200e3, 500e3, 1e6}) {
    // The bilinear transform prewarps at the cut-off: compare in warped frequency.
    auto warp = [&](double v) { return std::tan(std::numbers::pi * v / fs); };
    const double h2 =
        1.0 / (1.0 + std::pow(warp(f) / warp(hi), 8)) / (1.0 + std::pow(warp(lo) / warp(f), 8));
    EXPECT_NEAR(gain(f, fs, lo, hi), h2, 2e-3 + 0.01 * h2) << f;
  }
}

TEST(BandPass, KeepsAnOnsetWhereItWas) {
  // A 200 kHz Hann burst: the filtered burst's energy centroid stays where it was
  // (a causal 8th-order filter would delay it by microseconds).
  const double fs = 5e6;
  std::vector<double> x(5000, 0.0);
  for (int k = 2000; k < 2100; ++k) {
    const double u = static_cast<double>(k - 2000) / 100.0;
    x[k] = std::pow(std::sin(std::numbers::pi * u), 2) *
           std::sin(2 * std::numbers::pi * 200e3 * static_cast<double>(k) / fs);
  }
  const auto y = bandpass_zero_phase(x, 1.0 / fs, 50e3, 1e6);
  auto centroid = [](const std::vector<double>& v) {
    double m0 = 0.0, m1 = 0.0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      m0 += v[k] * v[k];
      m1 += static_cast<double>(k) * v[k] * v[k];
    }
    return m1 / m0;
  };
  EXPECT_NEAR(centroid(y), centroid(x), 0.5);
}

TEST(BandPass, RejectsImpossibleBands) {
  const std::vector<double> x(100, 0.0);
  EXPECT_THROW(bandpass_zero_phase(x, 1e-6, 0.0, 1e5), InputError);
  EXPECT_THROW(bandpass_zero_phase(x, 1e-6, 2e5, 1e5), InputError);
  EXPECT_THROW(bandpass_zero_phase(x, 1e-6, 1e4, 6e5), InputError);  // above Nyquist
  EXPECT_THROW(bandpass_zero_phase(std::vector<double>(3, 0.0), 1e-6, 1e4, 1e5), InputError);
}

}  // namespace
}  // namespace hvi::dsp
