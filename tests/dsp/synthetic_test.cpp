// Verification of the synthetic Lamb-wave records against closed forms.
#include "dsp/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace hvi::dsp {
namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

LambSignalOptions non_dispersive(double c) {
  LambSignalOptions o;
  o.s0_phase = [c](double) { return c; };
  o.a0_phase = [c](double) { return c; };
  o.geometric_spreading = false;
  o.highpass_hz = 0.0;
  return o;
}

TEST(SyntheticPulse, CompactSupportAndZeroMean) {
  const SourcePulse p{500e3, 2.0, 1e-6};
  EXPECT_EQ(p(1e-6), 0.0);
  EXPECT_EQ(p(1e-6 + p.duration_s()), 0.0);
  EXPECT_EQ(p(0.5e-6), 0.0);
  double sum = 0.0, peak = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double v = p(1e-6 + k * 1e-9);
    sum += v * 1e-9;
    peak = std::max(peak, std::abs(v));
  }
  EXPECT_NEAR(sum, 0.0, 1e-12 * 4e-6);
  EXPECT_GT(peak, 0.8);
  EXPECT_LE(peak, 1.0);
}

TEST(SyntheticDispersion, ClosedFormS0Limits) {
  const double cR = rayleigh_speed_approx(kAl2024ShearSpeed, kAl2024Poisson);
  EXPECT_NEAR(cR, 2990.0, 10.0);  // Al: c_R / c_T ~ 0.93
  const auto c = closed_form_s0(kAl2024PlateSpeed, cR, 0.002, kAl2024Poisson);
  EXPECT_NEAR(c(0.0), 5585.0, 1e-9);
  EXPECT_NEAR(c(1e9), cR, 1.0);
  // Low-frequency expansion c = c_p (1 - a (kh)^2), a = nu^2 / (6 (1 - nu)^2).
  const double nu = kAl2024Poisson, a = nu * nu / (6 * (1 - nu) * (1 - nu));
  const double f = 20e3, kh = 2 * M_PI * f * 0.001 / 5585.0;
  EXPECT_NEAR(c(f), 5585.0 * (1 - a * kh * kh), 5585.0 * 1e-6);
  for (double g = 0; g < 5e6; g += 1e5) EXPECT_GE(c(g), c(g + 1e5));  // monotone
}

TEST(SyntheticDispersion, ClosedFormA0Limits) {
  const double cR = rayleigh_speed_approx(kAl2024ShearSpeed, kAl2024Poisson);
  const auto c = closed_form_a0(kAl2024PlateSpeed, cR, 0.002);
  // Kirchhoff: c = sqrt(omega) (D / rho h)^(1/4), D / rho h = c_p^2 h^2 / 12.
  const double f = 1e3, w = 2 * M_PI * f;
  const double flex = std::sqrt(w) * std::pow(5585.0 * 5585.0 * 0.002 * 0.002 / 12.0, 0.25);
  EXPECT_NEAR(c(f), 1.0 / std::sqrt(1.0 / (flex * flex) + 1.0 / (cR * cR)), 1e-9 * flex);
  EXPECT_NEAR(c(f), flex, 2e-3 * flex);  // the cap is negligible at 1 kHz
  EXPECT_NEAR(c(1e9), cR, 0.01 * cR);
}

TEST(SyntheticSignal, NonDispersiveIsTheDelayedPulse) {
  // With a constant phase velocity the DFT synthesis must reproduce the pulse
  // delayed by r / c exactly (r / c a whole number of samples here).
  auto o = non_dispersive(5000.0);
  o.distance_m = 0.1;  // 20 us = 200 samples
  o.s0_pulse.start_s = 5e-6;
  const auto s = synthesize_lamb(o);
  double err = 0.0;
  for (std::size_t k = 0; k < o.samples; ++k)
    err = std::max(err, std::abs(s.s0[k] - o.s0_pulse(static_cast<double>(k) * o.dt_s - 20e-6)));
  EXPECT_LT(err, 1e-6);
  // The 1% envelope onset of a Hann burst lies within its first asin(0.1) T / pi
  // (where sin^2 reaches 1%); the broadband Hilbert envelope rises a little
  // earlier, but never before the causal start.
  const double start = 25e-6;
  EXPECT_GT(s.s0_onset_s, start);
  EXPECT_LT(s.s0_onset_s, start + std::asin(0.1) / M_PI * o.s0_pulse.duration_s());
  EXPECT_NEAR(envelope_onset_s(s.s0, 0.0, o.dt_s, 0.01), s.s0_onset_s, 1e-9);
}

TEST(SyntheticSignal, GeometricSpreadingAndAmplitudeRatio) {
  auto o = non_dispersive(5000.0);
  o.geometric_spreading = true;
  o.samples = 2000;
  o.distance_m = 0.05;
  const auto near = synthesize_lamb(o);
  o.distance_m = 0.2;
  const auto far = synthesize_lamb(o);
  EXPECT_NEAR(near.s0_peak / far.s0_peak, 2.0, 1e-3);  // 1 / sqrt(r)
  o.s0_to_a0_ratio = 0.25;
  o.a0_pulse = o.s0_pulse;
  const auto r = synthesize_lamb(o);
  EXPECT_NEAR(max_abs(r.a0) / r.s0_peak, 4.0, 1e-6);
}

TEST(SyntheticSignal, NoiseMatchesTheSnrDefinitionAndSeed) {
  LambSignalOptions o;
  o.samples = 20000;
  o.distance_m = 0.15;
  o.snr_db = 20.0;
  o.seed = 7;
  const auto s = synthesize_lamb(o);
  EXPECT_NEAR(s.noise_rms, s.s0_peak / 10.0, 1e-12);
  double ss = 0.0;
  for (std::size_t k = 0; k < o.samples; ++k) {
    const double n = s.noisy[k] - s.s0[k] - s.a0[k];
    ss += n * n;
  }
  EXPECT_NEAR(std::sqrt(ss / static_cast<double>(o.samples)), s.noise_rms, 0.03 * s.noise_rms);
  const auto same = synthesize_lamb(o);
  EXPECT_EQ(same.noisy, s.noisy);
  o.seed = 8;
  EXPECT_NE(synthesize_lamb(o).noisy, s.noisy);
}

TEST(SyntheticSignal, DispersiveRecordIsCausalAndArrivesAtPlateSpeed) {
  // Default closed-form Al 2024 curves, 10 MHz, 100 us: nothing (no A0
  // wrap-round either) may precede the S0 onset, and the onset lies within
  // the pulse's rise of r / c_p.
  for (double r : {0.05, 0.15, 0.3}) {
    LambSignalOptions o;
    o.distance_m = r;
    const auto s = synthesize_lamb(o);
    const double peak = s.s0_peak;
    const std::size_t k_on = static_cast<std::size_t>(s.s0_onset_s / o.dt_s);
    double before = 0.0;
    for (std::size_t k = 0; k + 10 < k_on; ++k)
      before = std::max(before, std::abs(s.s0[k] + s.a0[k]));
    EXPECT_LT(before, 2e-3 * peak) << "r = " << r;
    // The S0 group velocity peaks (at c_p) at f -> 0, so the leading edge is an
    // Airy-type front whose 1% point runs ahead of r / c_p by a width growing
    // like r^(1/3) (0.86 us at 0.3 m here).
    EXPECT_GT(s.s0_onset_s, r / 5585.0 - 1.5e-6) << "r = " << r;
    EXPECT_LT(s.s0_onset_s, r / 5585.0 + 1.0e-6) << "r = " << r;
    // A0 (100 kHz burst, group speed ~2.7 km/s) arrives well after S0 (and
    // after the 100 us record at 0.3 m).
    if (r > 0.2) continue;
    const double a0_onset = envelope_onset_s(s.a0, 0.0, o.dt_s, 0.01);
    EXPECT_GT(a0_onset, s.s0_onset_s + 0.3 * r / 5585.0) << "r = " << r;
  }
}

TEST(SyntheticSignal, RejectsBadOptions) {
  LambSignalOptions o;
  o.dt_s = 0.0;
  EXPECT_THROW(synthesize_lamb(o), InputError);
  o = {};
  o.distance_m = -1.0;
  EXPECT_THROW(synthesize_lamb(o), InputError);
  o = {};
  o.s0_phase = [](double) { return -1.0; };
  EXPECT_THROW(synthesize_lamb(o), InputError);
  o = {};
  o.samples = 0;
  EXPECT_THROW(synthesize_lamb(o), InputError);
}

}  // namespace
}  // namespace hvi::dsp
