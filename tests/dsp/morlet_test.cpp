// Verification of dsp/morlet against closed forms: a pure tone (the
// normalisation and the whole frequency profile exp(-omega0^2/2 (f0/fc-1)^2)),
// a Gaussian-modulated burst (closed-form CWT), a linear chirp's ridge, the
// cone of influence (e-folding of an edge spike), constant and tiny inputs,
// and the band-limited fast path against the full-length reference.
#include "dsp/morlet.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace {

using hvi::dsp::MorletOptions;
using hvi::dsp::MorletTransform;
using hvi::dsp::Scalogram;
constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-7;  // 10 MHz sampling, as in the simulations

MorletOptions opts(double fmin, double fmax, std::size_t nf, bool fast = true) {
  MorletOptions o;
  o.f_min_hz = fmin;
  o.f_max_hz = fmax;
  o.n_freq = nf;
  o.band_limited = fast;
  return o;
}

double scale_s(double omega0, double f) {
  return omega0 / (2.0 * kPi * f);
}

// |W| of x = exp(-(t-t0)^2/(2 tau^2)) cos(2 pi f0 (t-t0)) for the analytic
// Morlet filter G = 2 exp(-(f-fc)^2/(2 sigma^2)), sigma = fc/omega0.
double burst_cwt(double fc, double t, double f0, double tau, double t0, double omega0) {
  const double a = 1.0 / (2.0 * kPi * tau);
  const double sg = fc / omega0;
  const double v = a * a + sg * sg;
  return sg / std::sqrt(v) * std::exp(-(f0 - fc) * (f0 - fc) / (2.0 * v)) *
         std::exp(-2.0 * kPi * kPi * (t - t0) * (t - t0) * a * a * sg * sg / v);
}

std::vector<double> broadband(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 0.3);
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) * kDt;
    const double tb = t - 0.4e-3;
    x[j] = g(rng) + std::exp(-tb * tb / (2.0 * 20e-6 * 20e-6)) * std::cos(2 * kPi * 80e3 * tb) +
           0.5 * std::cos(2 * kPi * (300e3 * t + 0.5 * 1e9 * t * t));
  }
  return x;
}

// Parabolic peak in log-frequency over one column; returns the ridge frequency.
double ridge_frequency(const Scalogram& s, std::size_t k) {
  std::size_t ip = 0;
  for (std::size_t i = 1; i < s.n_freq(); ++i)
    if (s.at(i, k) > s.at(ip, k)) ip = i;
  if (ip == 0 || ip + 1 == s.n_freq()) return s.f_hz[ip];
  const double a = s.at(ip - 1, k), b = s.at(ip, k), c = s.at(ip + 1, k);
  const double den = a - 2 * b + c;
  const double d = den < 0 ? 0.5 * (a - c) / den : 0.0;
  const double step = std::log(s.f_hz[ip + 1] / s.f_hz[ip]);
  return s.f_hz[ip] * std::exp(d * step);
}

class MorletPaths : public ::testing::TestWithParam<bool> {};

TEST_P(MorletPaths, PureToneReadsItsAmplitudeAndTheClosedFormProfile) {
  const bool fast = GetParam();
  const std::size_t n = 10000;
  const double f0 = 200e3, amp = 2.5;
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j)
    x[j] = amp * std::cos(2 * kPi * f0 * static_cast<double>(j) * kDt + 0.4);
  // Log grid 100..400 kHz with 201 points: f0 is row 100.
  const auto o = opts(100e3, 400e3, 201, fast);
  const Scalogram s = hvi::dsp::scalogram(x, kDt, o);
  ASSERT_EQ(s.n_freq(), 201u);
  ASSERT_EQ(s.n_time, n);
  ASSERT_NEAR(s.f_hz[100], f0, 1e-6);
  const auto margin = static_cast<std::size_t>(5.0 * scale_s(o.omega0, o.f_min_hz) / kDt);
  double worst = 0.0;
  for (std::size_t i = 0; i < s.n_freq(); ++i) {
    const double r = f0 / s.f_hz[i] - 1.0;
    const double expected = amp * std::exp(-0.5 * o.omega0 * o.omega0 * r * r);
    for (std::size_t k = margin; k < n - margin; k += 7)
      worst = std::max(worst, std::abs(s.at(i, k) - expected) / amp);
  }
  EXPECT_LT(worst, 2e-4);  // normalisation and filter shape, relative to the amplitude
  for (std::size_t k = margin; k < n - margin; k += 101) {
    std::size_t ip = 0;
    for (std::size_t i = 1; i < s.n_freq(); ++i)
      if (s.at(i, k) > s.at(ip, k)) ip = i;
    EXPECT_EQ(ip, 100u) << k;
    EXPECT_NEAR(ridge_frequency(s, k), f0, 1e-3 * f0);
  }
  // Inside the reliable region the edge error of a switched-on tone is at
  // most 1 - Phi(sqrt 2) = 8 %.
  for (std::size_t k = 0; k < n; k += 3)
    if (s.reliable(100, k)) {
      EXPECT_GT(s.at(100, k), 0.9 * amp) << k;
    }
}

TEST_P(MorletPaths, GaussianBurstMatchesTheClosedFormTransform) {
  const bool fast = GetParam();
  const std::size_t n = 10000;
  const double f0 = 300e3, tau = 10e-6, t0 = 0.5e-3;
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) * kDt - t0;
    x[j] = std::exp(-t * t / (2 * tau * tau)) * std::cos(2 * kPi * f0 * t);
  }
  const auto o = opts(50e3, 2e6, 300, fast);
  const Scalogram s = hvi::dsp::scalogram(x, kDt, o);
  double worst = 0.0, peak = 0.0;
  std::size_t ip = 0, kp = 0;
  for (std::size_t i = 0; i < s.n_freq(); ++i)
    for (std::size_t k = 0; k < n; ++k) {
      const double expected = burst_cwt(s.f_hz[i], s.time_s(k), f0, tau, t0, o.omega0);
      worst = std::max(worst, std::abs(s.at(i, k) - expected));
      if (s.at(i, k) > peak) {
        peak = s.at(i, k);
        ip = i;
        kp = k;
      }
    }
  EXPECT_LT(worst, 2e-4);  // absolute, whole map; the peak is ~0.95
  // The ridge peaks at the burst time and at the closed-form ridge frequency
  // (slightly above f0 because the filter widens with fc).
  EXPECT_EQ(kp, static_cast<std::size_t>(t0 / kDt));
  std::size_t ie = 0;
  for (std::size_t i = 1; i < s.n_freq(); ++i)
    if (burst_cwt(s.f_hz[i], t0, f0, tau, t0, o.omega0) >
        burst_cwt(s.f_hz[ie], t0, f0, tau, t0, o.omega0))
      ie = i;
  EXPECT_EQ(ip, ie);
  EXPECT_NEAR(s.f_hz[ip], f0, 0.02 * f0);
  const double expected_peak = burst_cwt(s.f_hz[ip], t0, f0, tau, t0, o.omega0);
  EXPECT_NEAR(peak, expected_peak, 1e-3 * expected_peak);  // spec: within 2 %
}

TEST_P(MorletPaths, LinearChirpRidgeFollowsTheInstantaneousFrequency) {
  const bool fast = GetParam();
  const std::size_t n = 20000;  // 2 ms, 100 kHz -> 500 kHz
  const double f1 = 100e3, rate = 400e3 / 2e-3;
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) * kDt;
    x[j] = std::cos(2 * kPi * (f1 * t + 0.5 * rate * t * t));
  }
  const auto o = opts(50e3, 800e3, 200, fast);
  const Scalogram s = hvi::dsp::scalogram(x, kDt, o);
  double worst = 0.0;
  for (std::size_t k = 0; k < n; k += 50) {
    const double f_inst = f1 + rate * s.time_s(k);
    const double s_inst = scale_s(o.omega0, f_inst);
    const double t = s.time_s(k);
    if (t < 4 * s_inst || t > static_cast<double>(n) * kDt - 4 * s_inst) continue;
    worst = std::max(worst, std::abs(ridge_frequency(s, k) - f_inst) / f_inst);
  }
  EXPECT_LT(worst, 0.01);  // spec: a few %
  RecordProperty("chirp_ridge_rel_error", std::to_string(worst));
}

std::string path_name(const ::testing::TestParamInfo<bool>& p) {
  return p.param ? "fast" : "reference";
}
INSTANTIATE_TEST_SUITE_P(FastAndReference, MorletPaths, ::testing::Values(true, false), path_name);

TEST(Morlet, FastPathMatchesTheFullLengthReference) {
  const std::size_t n = 10000;
  const auto x = broadband(n, 42);
  for (double acc : {1e-3, 1e-4, 1e-6}) {
    auto o = opts(10e3, 2e6, 300, true);
    o.accuracy = acc;
    MorletTransform fast(n, kDt, o);
    o.band_limited = false;
    const Scalogram ref = hvi::dsp::scalogram(x, kDt, o);
    const Scalogram s = fast.compute(x);
    ASSERT_EQ(fast.fft_length(), MorletTransform(n, kDt, o).fft_length());
    EXPECT_LT(fast.row_length(0), fast.fft_length() / 16);  // it does decimate
    double worst_row = 0.0, worst_abs = 0.0, top = 0.0;
    for (std::size_t i = 0; i < s.n_freq(); ++i) {
      double row_top = 0.0, row_err = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        row_top = std::max(row_top, ref.at(i, k));
        row_err = std::max(row_err, std::abs(s.at(i, k) - ref.at(i, k)));
      }
      top = std::max(top, row_top);
      worst_abs = std::max(worst_abs, row_err);
      worst_row = std::max(worst_row, row_err / row_top);
    }
    // The error scales with the signal amplitude inside a row's band, which
    // can exceed the row's own peak when a strong component sits on the
    // filter's flank: relative to the map's peak it is ~accuracy, relative to
    // a weak row's own peak up to ~6x that.
    const double worst = worst_abs / top;
    EXPECT_LT(worst, 2.0 * acc) << acc;
    EXPECT_LT(worst_row, 10.0 * acc) << acc;
    RecordProperty("fast_vs_ref_row_" + std::to_string(acc), std::to_string(worst_row));
    RecordProperty("fast_vs_ref_" + std::to_string(acc), std::to_string(worst));
  }
}

TEST(Morlet, ConeOfInfluenceIsTheEFoldingTimeOfAnEdgeSpike) {
  const std::size_t n = 4000;
  for (bool fast : {true, false}) {
    const auto o = opts(100e3, 3e6, 60, fast);
    MorletTransform tr(n, kDt, o);
    std::vector<double> first(n, 0.0), last(n, 0.0);
    first[0] = 1.0;
    last[n - 1] = 1.0;
    const Scalogram a = tr.compute(first), b = tr.compute(last);
    const double e2 = std::exp(-2.0);
    for (std::size_t i = 0; i < a.n_freq(); ++i) {
      const std::size_t c = a.coi_begin[i];
      ASSERT_EQ(c, static_cast<std::size_t>(
                       std::ceil(std::sqrt(2.0) * scale_s(o.omega0, a.f_hz[i]) / kDt - 1e-9)));
      ASSERT_EQ(a.coi_end[i], n - c);
      ASSERT_GE(c, 2u);
      const double p0 = a.at(i, 0) * a.at(i, 0);
      EXPECT_LE(a.at(i, c) * a.at(i, c), e2 * p0 * (1 + 1e-3)) << i;
      EXPECT_GE(a.at(i, c - 1) * a.at(i, c - 1), e2 * p0 * (1 - 1e-3)) << i;
      EXPECT_FALSE(a.reliable(i, c - 1));
      EXPECT_TRUE(a.reliable(i, c));
      const double q0 = b.at(i, n - 1) * b.at(i, n - 1);
      const std::size_t e = b.coi_end[i];
      EXPECT_LE(b.at(i, e - 1) * b.at(i, e - 1), e2 * q0 * (1 + 1e-3)) << i;
      EXPECT_GE(b.at(i, e) * b.at(i, e), e2 * q0 * (1 - 1e-3)) << i;
      EXPECT_TRUE(b.reliable(i, e - 1));
      EXPECT_FALSE(b.reliable(i, e));
    }
  }
}

TEST(Morlet, ConstantSignalReadsZeroAwayFromTheEdges) {
  const std::size_t n = 10000;
  const std::vector<double> x(n, 5.0);
  for (bool fast : {true, false}) {
    const auto o = opts(20e3, 2e6, 100, fast);
    const Scalogram s = hvi::dsp::scalogram(x, kDt, o);
    for (std::size_t i = 0; i < s.n_freq(); ++i) {
      // The reference is limited by the filter's cut at DC, 2 exp(-omega0^2/2)
      // (the neglected admissibility term); the fast path's band truncation at
      // accuracy / 10 leaves side lobes of that order of the edge response.
      const auto m = static_cast<std::size_t>(7.0 * scale_s(o.omega0, s.f_hz[i]) / kDt);
      for (std::size_t k = m; k + m < n; ++k)
        ASSERT_LT(s.at(i, k), (fast ? 1e-5 : 3.0 * std::exp(-18.0)) * 5.0)
            << i << " " << k << " fast=" << fast;
      // At a step of height c the response is c/(2 pi) int G(f)/f df
      // = c 2 (1 + 1/omega0^2 + ...) / (sqrt(2 pi) omega0) ~ 0.137 c.
      if (s.f_hz[i] < 500e3) {
        const double w0 = o.omega0;
        EXPECT_NEAR(s.at(i, 0), 5.0 * 2.0 * (1.0 + 1.0 / (w0 * w0)) / (std::sqrt(2 * kPi) * w0),
                    0.01 * 0.685);
      }
    }
  }
}

TEST(Morlet, TinyInputsWork) {
  for (std::size_t n : {1u, 2u, 10u}) {
    std::vector<double> x(n);
    for (std::size_t j = 0; j < n; ++j) x[j] = std::sin(1.0 + static_cast<double>(j));
    for (bool fast : {true, false}) {
      const auto o = opts(100e3, 5e6, 20, fast);
      const Scalogram s = hvi::dsp::scalogram(x, kDt, o);
      ASSERT_EQ(s.magnitude.size(), 20 * n);
      for (double v : s.magnitude) EXPECT_TRUE(std::isfinite(v));
      for (std::size_t i = 0; i < 20; ++i) {
        EXPECT_LE(s.coi_begin[i], s.coi_end[i]);
        EXPECT_LE(s.coi_end[i], n);
      }
      EXPECT_EQ(s.coi_begin[0], n);  // 100 kHz cannot be resolved in 1 us
    }
  }
}

TEST(Morlet, ThreadsReuseAndLinearSpacing) {
  const std::size_t n = 6000;
  const auto x = broadband(n, 3), y = broadband(n, 4);
  auto o = opts(20e3, 1.5e6, 120, true);
  o.log_spacing = false;
  MorletTransform one(n, kDt, o);
  o.threads = 2;
  MorletTransform two(n, kDt, o);
  const auto f = one.frequencies_hz();
  EXPECT_NEAR(f[1] - f[0], (1.5e6 - 20e3) / 119.0, 1e-6);
  Scalogram s;
  one.compute(x, s, 1e-3);
  EXPECT_DOUBLE_EQ(s.t0_s, 1e-3);
  EXPECT_EQ(two.compute(x).magnitude, s.magnitude);
  one.compute(y, s);  // reuse the storage with another trace
  EXPECT_EQ(two.compute(y).magnitude, s.magnitude);
  EXPECT_EQ(hvi::dsp::scalogram(y, kDt, o).magnitude, s.magnitude);
}

TEST(Morlet, OtherOmega0KeepsTheNormalisation) {
  const std::size_t n = 10000;
  const double f0 = 500e3;
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) x[j] = std::sin(2 * kPi * f0 * static_cast<double>(j) * kDt);
  for (double w0 : {5.0, 12.0, 24.0}) {
    auto o = opts(f0, f0, 1, true);
    o.omega0 = w0;
    const Scalogram s = hvi::dsp::scalogram(x, kDt, o);
    for (std::size_t k = s.coi_begin[0] * 3; k + s.coi_begin[0] * 3 < n; k += 13)
      ASSERT_NEAR(s.at(0, k), 1.0, 2e-4) << w0;
  }
}

TEST(Morlet, BadInputIsRejected) {
  const std::size_t n = 100;
  EXPECT_THROW(MorletTransform(n, kDt, opts(0.0, 1e6, 10)), hvi::InputError);
  EXPECT_THROW(MorletTransform(n, kDt, opts(2e6, 1e6, 10)), hvi::InputError);
  EXPECT_THROW(MorletTransform(n, kDt, opts(1e5, 6e6, 10)), hvi::InputError);  // > Nyquist
  EXPECT_THROW(MorletTransform(n, kDt, opts(1e5, 1e6, 0)), hvi::InputError);
  EXPECT_THROW(MorletTransform(0, kDt, opts(1e5, 1e6, 10)), hvi::InputError);
  EXPECT_THROW(MorletTransform(n, 0.0, opts(1e5, 1e6, 10)), hvi::InputError);
  auto o = opts(1e5, 1e6, 10);
  o.omega0 = 3.0;
  EXPECT_THROW(MorletTransform(n, kDt, o), hvi::InputError);
  o.omega0 = 6.0;
  o.accuracy = 0.5;
  EXPECT_THROW(MorletTransform(n, kDt, o), hvi::InputError);
  EXPECT_THROW(MorletTransform(10000000, kDt, opts(1e5, 1e6, 300)), hvi::InputError);  // 24 GB
  MorletTransform tr(n, kDt, opts(1e5, 1e6, 10));
  std::vector<double> x(n, 0.0);
  EXPECT_THROW(tr.compute(std::vector<double>(n + 1, 0.0)), hvi::InputError);
  x[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(tr.compute(x), hvi::InputError);
}

}  // namespace
