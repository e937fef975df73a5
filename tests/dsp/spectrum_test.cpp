// Verification of dsp/spectrum: Parseval, window amplitude corrections
// (on-bin and the published half-bin scalloping losses, Harris 1978), peak
// interpolation, constant and degenerate inputs, bad input.
#include "dsp/spectrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/error.hpp"

namespace {

using hvi::dsp::energy_fraction_below;
using hvi::dsp::peak_frequency_hz;
using hvi::dsp::Spectrum;
using hvi::dsp::SpectrumAnalyzer;
using hvi::dsp::SpectrumOptions;
using hvi::dsp::Window;
constexpr double kPi = std::numbers::pi;

std::vector<double> noise(std::size_t n, unsigned seed, double offset = 0.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  for (auto& v : x) v = offset + g(rng);
  return x;
}

std::vector<double> tone(std::size_t n, double dt, double f, double a, double phase = 0.0) {
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j)
    x[j] = a * std::cos(2.0 * kPi * f * static_cast<double>(j) * dt + phase);
  return x;
}

double sum_energy(const Spectrum& s) {
  double e = 0.0;
  for (double v : s.energy) e += v;
  return e * s.df_hz;
}

TEST(Spectrum, ParsevalRectangularEvenOddAndPadded) {
  const double dt = 1e-7;
  for (std::size_t n : {1000u, 999u, 10u, 1u}) {
    for (std::size_t pad : {std::size_t{0}, std::size_t{4096}}) {
      const auto x = noise(n, 7 + static_cast<unsigned>(n), 0.3);
      SpectrumOptions o;
      o.window = Window::rectangular;
      o.detrend = false;
      o.zero_pad_to = pad;
      const Spectrum s = hvi::dsp::spectrum(x, dt, o);
      double e_time = 0.0;
      for (double v : x) e_time += v * v * dt;
      const std::size_t nfft = pad == 0 ? n : pad;
      ASSERT_EQ(s.f_hz.size(), nfft / 2 + 1);
      EXPECT_NEAR(s.df_hz, 1.0 / (static_cast<double>(nfft) * dt), 1e-9);
      EXPECT_NEAR(sum_energy(s), e_time, 1e-12 * e_time) << "n=" << n << " pad=" << pad;
    }
  }
}

TEST(Spectrum, DetrendRemovesTheMeanBeforeParseval) {
  const double dt = 2e-7;
  const auto x = noise(2048, 11, 5.0);
  SpectrumOptions o;
  o.window = Window::rectangular;
  const Spectrum s = hvi::dsp::spectrum(x, dt, o);
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double e_time = 0.0;
  for (double v : x) e_time += (v - mean) * (v - mean) * dt;
  EXPECT_NEAR(sum_energy(s), e_time, 1e-11 * e_time);
  EXPECT_LT(s.amplitude[0], 1e-12);
}

TEST(Spectrum, TaperedEnergyIsNormalisedByThePowerGain) {
  const double dt = 1e-7;
  const std::size_t n = 3000;
  const auto x = noise(n, 3);
  for (Window w : {Window::hann, Window::hamming, Window::blackman, Window::tukey}) {
    SpectrumOptions o;
    o.window = w;
    o.detrend = false;
    const auto win = hvi::dsp::window_values(n, w, o.tukey_alpha);
    double u = 0.0, e_w = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      u += win[j] * win[j] / static_cast<double>(n);
      e_w += win[j] * win[j] * x[j] * x[j] * dt;
    }
    const Spectrum s = hvi::dsp::spectrum(x, dt, o);
    EXPECT_NEAR(sum_energy(s), e_w / u, 1e-11 * e_w / u);
  }
  // Published power gains U (Harris 1978): Hann 0.375, Hamming 0.3974, Blackman 0.3046.
  auto gain = [&](Window w) {
    const auto win = hvi::dsp::window_values(100000, w);
    double u = 0.0;
    for (double v : win) u += v * v;
    return u / 100000.0;
  };
  EXPECT_NEAR(gain(Window::hann), 0.375, 1e-4);
  EXPECT_NEAR(gain(Window::hamming), 0.3974, 1e-4);
  EXPECT_NEAR(gain(Window::blackman), 0.3046, 1e-4);
}

TEST(Spectrum, SinusoidOnABinReadsItsAmplitudeForEveryWindow) {
  const double dt = 1e-7;
  const std::size_t n = 2000;
  const double df = 1.0 / (static_cast<double>(n) * dt);
  const double a = 2.5;
  const auto x = tone(n, dt, 150.0 * df, a, 0.7);
  for (Window w :
       {Window::rectangular, Window::hann, Window::hamming, Window::blackman, Window::tukey}) {
    SpectrumOptions o;
    o.window = w;
    const Spectrum s = hvi::dsp::spectrum(x, dt, o);
    const double tol = w == Window::rectangular ? 1e-10 : 2e-3;
    EXPECT_NEAR(s.amplitude[150], a, tol * a) << static_cast<int>(w);
  }
}

TEST(Spectrum, HalfBinScallopingLossMatchesPublishedValues) {
  // Harris (1978), Table 1: scalloping loss 3.92 dB, 1.42 dB, 1.78 dB, 1.10 dB.
  const double dt = 1e-7;
  const std::size_t n = 4000;
  const double df = 1.0 / (static_cast<double>(n) * dt);
  const auto x = tone(n, dt, 200.5 * df, 1.0);
  const struct {
    Window w;
    double loss_db;
  } cases[] = {{Window::rectangular, 3.92},
               {Window::hann, 1.42},
               {Window::hamming, 1.78},
               {Window::blackman, 1.10}};
  for (const auto& c : cases) {
    SpectrumOptions o;
    o.window = c.w;
    const Spectrum s = hvi::dsp::spectrum(x, dt, o);
    const double expected = std::pow(10.0, -c.loss_db / 20.0);
    EXPECT_NEAR(s.amplitude[200], expected, 0.01 * expected) << static_cast<int>(c.w);
    EXPECT_NEAR(s.amplitude[201], expected, 0.01 * expected) << static_cast<int>(c.w);
  }
}

TEST(Spectrum, PeakFrequencyInterpolationIsAccurateBetweenBins) {
  const double dt = 1e-7;
  const std::size_t n = 5000;
  const double df = 1.0 / (static_cast<double>(n) * dt);
  double worst_hann = 0.0, worst_padded = 0.0;
  for (int i = 0; i <= 10; ++i) {
    const double f = (300.0 + 0.1 * i) * df;
    const auto x = tone(n, dt, f, 1.0, 0.3 * i);
    const Spectrum s = hvi::dsp::spectrum(x, dt);
    worst_hann = std::max(worst_hann, std::abs(peak_frequency_hz(s) - f) / df);
    SpectrumOptions o;
    o.zero_pad_to = 4 * n;
    const Spectrum sp = hvi::dsp::spectrum(x, dt, o);
    worst_padded = std::max(worst_padded, std::abs(peak_frequency_hz(sp) - f) / df);
  }
  // Log-parabolic interpolation on the Hann main lobe: below 0.02 bin.
  EXPECT_LT(worst_hann, 0.02);
  EXPECT_LT(worst_padded, 0.005);
  RecordProperty("worst_hann_bins", std::to_string(worst_hann));
  // f_min_hz skips a stronger low-frequency line.
  auto x = tone(n, dt, 40.0 * df, 3.0);
  const auto hi = tone(n, dt, 500.25 * df, 1.0);
  for (std::size_t j = 0; j < n; ++j) x[j] += hi[j];
  const Spectrum s = hvi::dsp::spectrum(x, dt);
  EXPECT_NEAR(peak_frequency_hz(s), 40.0 * df, 0.02 * df);
  EXPECT_NEAR(peak_frequency_hz(s, 100.0 * df), 500.25 * df, 0.02 * df);
}

TEST(Spectrum, ConstantSignal) {
  const double dt = 1e-6;
  const std::vector<double> x(777, 3.7);
  SpectrumOptions o;
  o.window = Window::rectangular;
  o.detrend = false;
  const Spectrum raw = hvi::dsp::spectrum(x, dt, o);
  EXPECT_NEAR(raw.amplitude[0], 3.7, 1e-12);
  for (std::size_t k = 1; k < raw.amplitude.size(); ++k) EXPECT_LT(raw.amplitude[k], 1e-12);
  EXPECT_DOUBLE_EQ(peak_frequency_hz(raw), 0.0);
  EXPECT_NEAR(energy_fraction_below(raw, 1.0), 1.0, 1e-12);
  // Detrended (default), the spectrum is zero to rounding; no finite garbage.
  const Spectrum s = hvi::dsp::spectrum(x, dt);
  for (double v : s.amplitude) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_LT(v, 1e-13);
  }
  // An exactly zero trace has no peak and no energy fraction.
  const std::vector<double> zeros(100, 0.0);
  const Spectrum z = hvi::dsp::spectrum(zeros, dt);
  EXPECT_TRUE(std::isnan(peak_frequency_hz(z)));
  EXPECT_TRUE(std::isnan(energy_fraction_below(z, 1e5)));
}

TEST(Spectrum, EnergyFractionOfTwoTones) {
  const double dt = 1e-7;
  const std::size_t n = 20000;
  auto x = tone(n, dt, 100e3, 1.0);
  const auto b = tone(n, dt, 1.5e6, 2.0, 1.0);
  for (std::size_t j = 0; j < n; ++j) x[j] += b[j];
  const Spectrum s = hvi::dsp::spectrum(x, dt);
  EXPECT_NEAR(energy_fraction_below(s, 1e6), 1.0 / 5.0, 1e-4);
  EXPECT_NEAR(energy_fraction_below(s, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(energy_fraction_below(s, 1e9), 1.0, 1e-15);
}

TEST(Spectrum, TinyAndLongInputsStayFinite) {
  const double dt = 1e-7;
  for (std::size_t n : {1u, 2u, 3u, 10u}) {
    const auto x = noise(n, 5);
    for (Window w : {Window::rectangular, Window::hann, Window::tukey}) {
      SpectrumOptions o;
      o.window = w;
      const Spectrum s = hvi::dsp::spectrum(x, dt, o);
      ASSERT_EQ(s.amplitude.size(), n / 2 + 1);
      for (std::size_t k = 0; k < s.amplitude.size(); ++k) {
        EXPECT_TRUE(std::isfinite(s.amplitude[k]));
        EXPECT_TRUE(std::isfinite(s.energy[k]));
      }
    }
  }
  // 1e6 samples: a 123.4 kHz line in noise is found, Parseval holds.
  const std::size_t n = 1000000;
  auto x = noise(n, 9);
  const auto t = tone(n, dt, 123.4e3, 0.5);
  for (std::size_t j = 0; j < n; ++j) x[j] += t[j];
  SpectrumOptions o;
  o.window = Window::rectangular;
  o.detrend = false;
  const Spectrum s = hvi::dsp::spectrum(x, dt, o);
  double e_time = 0.0;
  for (double v : x) e_time += v * v * dt;
  EXPECT_NEAR(sum_energy(s), e_time, 1e-10 * e_time);
  EXPECT_NEAR(peak_frequency_hz(s), 123.4e3, 0.5 * s.df_hz);
}

TEST(Spectrum, AnalyzerIsReusableAndThreadSafe) {
  const double dt = 1e-7;
  const std::size_t n = 4096;
  const SpectrumAnalyzer an(n, dt);
  const auto a = noise(n, 1), b = noise(n, 2);
  const Spectrum ra = hvi::dsp::spectrum(a, dt), rb = hvi::dsp::spectrum(b, dt);
  Spectrum sa, sb;
  std::thread t1([&] {
    for (int i = 0; i < 20; ++i) sa = an.compute(a);
  });
  std::thread t2([&] {
    for (int i = 0; i < 20; ++i) sb = an.compute(b);
  });
  t1.join();
  t2.join();
  EXPECT_EQ(sa.amplitude, ra.amplitude);
  EXPECT_EQ(sb.energy, rb.energy);
}

TEST(Spectrum, BadInputIsRejected) {
  const double dt = 1e-7;
  auto x = noise(100, 4);
  x[42] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hvi::dsp::spectrum(x, dt), hvi::InputError);
  x[42] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(hvi::dsp::spectrum(x, dt), hvi::InputError);
  x[42] = 0.0;
  EXPECT_THROW(hvi::dsp::spectrum(x, 0.0), hvi::InputError);
  EXPECT_THROW(hvi::dsp::spectrum(x, -1e-7), hvi::InputError);
  EXPECT_THROW(hvi::dsp::spectrum(std::vector<double>{}, dt), hvi::InputError);
  SpectrumOptions o;
  o.zero_pad_to = 50;
  EXPECT_THROW(hvi::dsp::spectrum(x, dt, o), hvi::InputError);
  o.zero_pad_to = 0;
  o.window = Window::tukey;
  o.tukey_alpha = 1.5;
  EXPECT_THROW(hvi::dsp::spectrum(x, dt, o), hvi::InputError);
  const SpectrumAnalyzer an(100, dt);
  EXPECT_THROW(an.compute(noise(99, 1)), hvi::InputError);
  try {
    x[7] = std::numeric_limits<double>::quiet_NaN();
    an.compute(x);
    FAIL();
  } catch (const hvi::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 7"), std::string::npos);
  }
}

}  // namespace
