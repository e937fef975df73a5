// Arrival pickers on synthetic dispersive S0 + A0 records with a known onset
// (dsp/synthetic.hpp: the 1% envelope point of the noise-free S0 packet).
#include "dsp/pickers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <limits>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dsp/synthetic.hpp"

namespace hvi::dsp {
namespace {

constexpr PickMethod kMethods[] = {PickMethod::threshold, PickMethod::sta_lta, PickMethod::aic,
                                   PickMethod::hinkley};

// One face (S0 + A0) at 0.15 m, 10 MHz, 100 us: S0 near 27 us, A0 near 55 us.
LambSignalOptions record(double snr_db, std::uint64_t seed) {
  LambSignalOptions o;
  o.distance_m = 0.15;
  o.snr_db = snr_db;
  o.seed = seed;
  return o;
}

struct Stats {
  double median_abs = 0, p95_abs = 0, max_abs = 0, median_bias = 0, mean_quality = 0;
  int picked = 0, total = 0;
};

Stats study(PickMethod method, double snr_db, int seeds, PickOptions opt = {}) {
  opt.method = method;
  std::vector<double> err, abs_err;
  Stats s;
  for (int i = 0; i < seeds; ++i) {
    const auto sig = synthesize_lamb(record(snr_db, 1000 + static_cast<std::uint64_t>(i)));
    const Pick p = pick_arrival(sig.noisy, 0.0, 1e-7, opt);
    ++s.total;
    s.mean_quality += p.quality / seeds;
    if (!p.arrival_s) continue;
    ++s.picked;
    err.push_back(*p.arrival_s - sig.s0_onset_s);
    abs_err.push_back(std::abs(err.back()));
  }
  if (err.empty()) return s;
  std::sort(err.begin(), err.end());
  std::sort(abs_err.begin(), abs_err.end());
  s.median_bias = err[err.size() / 2];
  s.median_abs = abs_err[abs_err.size() / 2];
  s.p95_abs = abs_err[std::min(abs_err.size() - 1, (abs_err.size() * 95) / 100)];
  s.max_abs = abs_err.back();
  return s;
}

TEST(PickerMethod, ParsesNamesAndRejectsOthers) {
  EXPECT_EQ(parse_pick_method("aic"), PickMethod::aic);
  EXPECT_EQ(parse_pick_method("sta-lta"), PickMethod::sta_lta);
  EXPECT_EQ(parse_pick_method("sta_lta"), PickMethod::sta_lta);
  EXPECT_EQ(parse_pick_method("threshold"), PickMethod::threshold);
  EXPECT_EQ(parse_pick_method("hinkley"), PickMethod::hinkley);
  EXPECT_THROW(parse_pick_method("AIC2"), InputError);
  EXPECT_THROW(parse_pick_method(""), InputError);
  for (auto m : kMethods) EXPECT_EQ(parse_pick_method(to_string(m)), m);
}

void print(const char* what, PickMethod m, double snr, const Stats& s) {
  std::printf(
      "%s %-9s %4.0f dB: picked %2d/%2d  |err| median %.3f us p95 %.3f us  bias %+.3f us  q %.3f\n",
      what, to_string(m).c_str(), snr, s.picked, s.total, s.median_abs * 1e6, s.p95_abs * 1e6,
      s.median_bias * 1e6, s.mean_quality);
  ::testing::Test::RecordProperty(what + std::string("_") + to_string(m) + "_" +
                                      std::to_string(static_cast<int>(snr)) + "dB_median_us",
                                  std::to_string(s.median_abs * 1e6));
}

// Dispersive S0 + A0 on one face at 0.15 m. The S0 group velocity peaks at
// f -> 0, so the packet opens with a slow Airy-type front: the 1% envelope point
// (the reference) precedes the steep rise by ~0.5 us, and a picker can only see
// the front once it clears the noise. Hence errors are late biases that grow
// as the SNR falls (at 20 dB the front is visible from ~10% of the peak, about
// 2 us after the 1% point). Tolerances are those biases plus 0.2-0.5 us.
TEST(PickerAccuracy, DispersiveS0A0AtThreeSnrs) {
  const int seeds = 40;
  std::vector<double> q40, q20, q10;
  for (auto m : kMethods) {
    const Stats s40 = study(m, 40, seeds), s20 = study(m, 20, seeds), s10 = study(m, 10, seeds);
    print("dispersive", m, 40, s40);
    print("dispersive", m, 20, s20);
    print("dispersive", m, 10, s10);
    EXPECT_EQ(s40.picked, seeds) << to_string(m);
    EXPECT_EQ(s20.picked, seeds) << to_string(m);
    EXPECT_LT(s40.median_abs, 0.8e-6) << to_string(m);
    EXPECT_LT(s40.p95_abs, 2.0e-6) << to_string(m);
    EXPECT_LT(s20.median_abs, 2.5e-6) << to_string(m);
    EXPECT_LT(s20.p95_abs, 2.6e-6) << to_string(m);
    if (m != PickMethod::threshold) {
      // At 10 dB the S0 peak is 3.2 sigma: the STA/LTA-based pickers still
      // find it (window energy) in at least 90% of the seeds, within the 20 dB
      // bias plus 1 us; a miss is allowed (quality ~0.02-0.07 there).
      EXPECT_GE(s10.picked, seeds * 9 / 10) << to_string(m);
      EXPECT_LT(s10.median_abs, 3.0e-6) << to_string(m);
      EXPECT_LT(s10.p95_abs, 4.0e-6) << to_string(m);
    }
    // (threshold, k = 5: the 10 dB S0 never reaches 5 sigma, so it fires on the
    // larger A0 tens of us later; its quality must say so.)
    EXPECT_GT(s40.mean_quality, s20.mean_quality) << to_string(m);
    EXPECT_GT(s20.mean_quality, s10.mean_quality) << to_string(m);
    EXPECT_LT(s10.mean_quality, 0.25) << to_string(m);
  }
  EXPECT_LT(study(PickMethod::aic, 40, seeds).median_abs, 0.5e-6);
}

// A sharp (non-dispersive) onset: the AIC change point is within 0.2 us at
// 40 dB and 10 MHz sampling (a Hann burst reaches 1 sigma ~ 0.1 us after 1%).
TEST(PickerAccuracy, SharpOnsetAicWithinTwoTenthsOfAMicrosecond) {
  std::vector<double> err;
  for (int i = 0; i < 40; ++i) {
    LambSignalOptions o = record(40, 500 + static_cast<std::uint64_t>(i));
    o.s0_phase = [](double) { return 5585.0; };
    o.s0_pulse.centre_hz = 500e3;  // a 4 us burst: 1% -> 2% of the peak in 0.05 us
    const auto sig = synthesize_lamb(o);
    const Pick p = pick_arrival(sig.noisy, 0.0, 1e-7, {.method = PickMethod::aic});
    ASSERT_TRUE(p.arrival_s);
    err.push_back(std::abs(*p.arrival_s - sig.s0_onset_s));
  }
  std::sort(err.begin(), err.end());
  std::printf("sharp aic 40 dB |err| median %.3f us max %.3f us\n", err[20] * 1e6,
              err.back() * 1e6);
  EXPECT_LT(err[20], 0.2e-6);
  EXPECT_LT(err.back(), 0.4e-6);
}

TEST(PickerDead, ZeroConstantAndNoiseGiveNoTime) {
  for (auto m : kMethods)
    for (bool screen : {false, true}) {
      PickOptions o;
      o.method = m;
      o.screen_s0 = screen;
      const std::vector<double> zeros(1000, 0.0), constant(1000, 3.7);
      for (const auto* x : {&zeros, &constant}) {
        const Pick p = pick_arrival(*x, 0.0, 1e-7, o);
        EXPECT_FALSE(p.arrival_s) << to_string(m);
        EXPECT_EQ(p.quality, 0.0) << to_string(m);
      }
      for (std::size_t n : {1000u, 100000u})
        for (std::uint64_t seed = 0; seed < 20; ++seed) {
          std::vector<double> x(n, 0.25);
          std::mt19937_64 rng(seed);
          add_white_noise(x, 0.01, rng);
          const Pick p = pick_arrival(x, 0.0, 1e-7, o);
          EXPECT_FALSE(p.arrival_s) << to_string(m) << " n " << n << " seed " << seed;
          EXPECT_EQ(p.quality, 0.0) << to_string(m) << " n " << n << " seed " << seed;
        }
    }
}

TEST(PickerStability, TinyTracesClippingAndOffset) {
  for (std::size_t n = 0; n <= 10; ++n) {
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = k > n / 2 ? 1.0 : 0.0;
    for (auto m : kMethods) {
      PickOptions o;
      o.method = m;
      const Pick p = pick_arrival(x, 0.0, 1e-7, o);
      EXPECT_GE(p.quality, 0.0);
      EXPECT_LE(p.quality, 1.0);
      if (p.arrival_s) {
        EXPECT_TRUE(std::isfinite(*p.arrival_s));
      }
    }
  }
  // Clipped at 20% of the S0 peak (saturated preamplifier) and offset by a DC
  // level. The onset lies in the unclipped low-level part, but clipping flattens
  // the variance after it, which moves the AIC/Hinkley minimum by up to 0.5 us.
  const auto sig = synthesize_lamb(record(40, 3));
  for (auto m : kMethods) {
    PickOptions o;
    o.method = m;
    const Pick ref = pick_arrival(sig.noisy, 0.0, 1e-7, o);
    std::vector<double> clipped = sig.noisy, offset = sig.noisy;
    const double c = 0.2 * sig.s0_peak;
    for (auto& v : clipped) v = std::clamp(v, -c, c);
    for (auto& v : offset) v += 5.0;
    const Pick pc = pick_arrival(clipped, 0.0, 1e-7, o), po = pick_arrival(offset, 0.0, 1e-7, o);
    ASSERT_TRUE(ref.arrival_s && pc.arrival_s && po.arrival_s) << to_string(m);
    EXPECT_NEAR(*pc.arrival_s, *ref.arrival_s, 0.5e-6) << to_string(m);
    EXPECT_NEAR(*po.arrival_s, *ref.arrival_s, 1e-9) << to_string(m);
  }
}

TEST(PickerStability, LongTraceWithLateArrival) {
  // 1e6 samples (0.1 s at 10 MHz) of noise with one packet at 90 ms.
  const auto sig = synthesize_lamb(record(30, 11));
  std::vector<double> x(1000000, 0.0);
  std::mt19937_64 rng(5);
  add_white_noise(x, sig.noise_rms, rng);
  const std::size_t at = 900000;
  for (std::size_t k = 0; k < sig.s0.size(); ++k) x[at + k] += sig.s0[k] + sig.a0[k];
  for (auto m : {PickMethod::aic, PickMethod::sta_lta}) {
    PickOptions o;
    o.method = m;
    const Pick p = pick_arrival(x, 0.0, 1e-7, o);
    ASSERT_TRUE(p.arrival_s) << to_string(m);
    EXPECT_NEAR(*p.arrival_s, 0.09 + sig.s0_onset_s, 2.5e-6) << to_string(m);
  }
}

TEST(PickerScreening, RemovesTheA0Part) {
  const auto sig = synthesize_lamb(record(40, 21));
  PickOptions o{.method = PickMethod::aic};
  const ScreenedTrace s = screen_first_arrival(sig.noisy, 0.0, 1e-7, o);
  ASSERT_TRUE(s.start_s && s.end_s);
  const double a0_onset = envelope_onset_s(sig.a0, 0.0, 1e-7, 0.01);
  EXPECT_LT(*s.start_s, sig.s0_onset_s + 1e-6);
  EXPECT_LT(*s.end_s, a0_onset);
  EXPECT_GT(*s.end_s, sig.s0_onset_s + 2e-6);
  double a0_energy = 0.0, kept_a0 = 0.0, s0_energy = 0.0, kept_s0 = 0.0;
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    a0_energy += sig.a0[k] * sig.a0[k];
    s0_energy += sig.s0[k] * sig.s0[k];
    if (s.samples[k] != 0.0) {
      kept_a0 += sig.a0[k] * sig.a0[k];
      kept_s0 += sig.s0[k] * sig.s0[k];
    }
    if (static_cast<double>(k) * 1e-7 > *s.end_s + 1e-12) {
      EXPECT_EQ(s.samples[k], 0.0);
    }
  }
  EXPECT_LT(kept_a0, 1e-3 * a0_energy);
  EXPECT_GT(kept_s0, 0.9 * s0_energy);
  o.screen_s0 = true;
  const Pick p = pick_arrival(sig.noisy, 0.0, 1e-7, o);
  ASSERT_TRUE(p.arrival_s);
  EXPECT_NEAR(*p.arrival_s, sig.s0_onset_s, 0.8e-6);
}

TEST(PickerSet, PicksOneChannelPerGaugeOnTheS0Half) {
  TraceSet set;
  set.dt_s = 1e-7;
  std::mt19937_64 rng(9);
  for (double r : {0.1, 0.2}) {
    LambSignalOptions o = record(60, 1);
    o.distance_m = r;
    const auto sig = synthesize_lamb(o);
    Trace top{"g" + std::to_string(static_cast<int>(r * 100)) + ".top", sig.s0};
    Trace bottom{top.id.substr(0, top.id.size() - 4) + ".bottom", sig.s0};
    for (std::size_t k = 0; k < sig.s0.size(); ++k) {
      top.samples[k] += sig.a0[k];
      bottom.samples[k] -= sig.a0[k];
    }
    add_white_noise(top.samples, 0.01 * sig.s0_peak, rng);
    add_white_noise(bottom.samples, 0.01 * sig.s0_peak, rng);
    set.traces.push_back(top);
    set.traces.push_back(bottom);
  }
  set.traces.push_back(Trace{"dead", std::vector<double>(1000, 0.0)});
  const auto arrivals = pick_arrivals(set, {.method = PickMethod::aic});
  ASSERT_EQ(arrivals.size(), 3u);
  EXPECT_EQ(arrivals[0].id, "g10");
  EXPECT_EQ(arrivals[1].id, "g20");
  EXPECT_EQ(arrivals[2].id, "dead");
  ASSERT_TRUE(arrivals[0].arrival_s && arrivals[1].arrival_s);
  EXPECT_FALSE(arrivals[2].arrival_s);
  EXPECT_EQ(arrivals[2].quality, 0.0);
  // The S0 difference between 0.1 m and 0.2 m at the plate speed, within the
  // spread of the dispersive front (0.5 us).
  EXPECT_NEAR(*arrivals[1].arrival_s - *arrivals[0].arrival_s, 0.1 / 5585.0, 0.5e-6);
}

TEST(PickerInput, RejectsBadSamplingAndSamples) {
  std::vector<double> x(100, 0.0);
  EXPECT_THROW(pick_arrival(x, 0.0, 0.0, {}), InputError);
  EXPECT_THROW(pick_arrival(x, 0.0, -1e-7, {}), InputError);
  x[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(pick_arrival(x, 0.0, 1e-7, {}), InputError);
  PickOptions o;
  o.trigger_ratio = 0.5;
  EXPECT_THROW(pick_arrival(std::vector<double>(100, 0.0), 0.0, 1e-7, o), InputError);
}

}  // namespace
}  // namespace hvi::dsp

namespace hvi::dsp {
namespace {

// A noise-free front as an explicit solver writes it: a smooth pulse whose
// leading edge rises exponentially out of round-off for microseconds.
std::vector<double> noise_free_front(double peak_s, double scale, std::size_t n = 1000) {
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * 1e-7 - peak_s;
    x[k] = -scale * std::exp(-0.5 * t * t / (0.7e-6 * 0.7e-6));
  }
  return x;
}

// threshold-cfd times the lobe at half its peak, whatever the gain: the same
// pick at any amplitude, and not the precursor 2-3 us ahead of it.
TEST(PickerThresholdCfd, NoiseFreeFrontIsTimedAtHalfItsPeakAtAnyGain) {
  const double half = 0.7e-6 * std::sqrt(2.0 * std::log(2.0));  // half-max before the peak
  for (double scale : {1e-9, 1.0, 1e6}) {
    const auto x = noise_free_front(50e-6, scale);
    const Pick p = pick_arrival(x, 0.0, 1e-7, {});
    ASSERT_TRUE(p.arrival_s) << scale;
    EXPECT_NEAR(*p.arrival_s, 50e-6 - half, 2e-9) << scale;
    EXPECT_GT(p.quality, 0.9);
    // The old rule (a threshold at 5 x the noise floor) fires in the precursor.
    const Pick t = pick_arrival(x, 0.0, 1e-7, {.method = PickMethod::threshold});
    ASSERT_TRUE(t.arrival_s);
    EXPECT_LT(*t.arrival_s, 50e-6 - 2.5e-6);
  }
}

// With noise, the first lobe above the hit level is the one timed; a weaker
// record (farther sensor) of the same shape gives the same time.
TEST(PickerThresholdCfd, NoisyLobeTimeDoesNotWalkWithAmplitude) {
  std::mt19937_64 rng(3);
  std::vector<double> times;
  for (double scale : {1.0, 0.1}) {
    auto x = noise_free_front(60e-6, scale);
    add_white_noise(x, 1e-3, rng);
    const Pick p = pick_arrival(x, 0.0, 1e-7, {});
    ASSERT_TRUE(p.arrival_s);
    times.push_back(*p.arrival_s);
  }
  EXPECT_NEAR(times[0], times[1], 0.05e-6);
}

TEST(PickerThresholdCfd, MethodNamesRoundTrip) {
  for (auto m : {PickMethod::threshold_cfd, PickMethod::threshold_aic, PickMethod::threshold,
                 PickMethod::sta_lta, PickMethod::aic, PickMethod::hinkley})
    EXPECT_EQ(parse_pick_method(to_string(m)), m);
  EXPECT_EQ(parse_pick_method("threshold_cfd"), PickMethod::threshold_cfd);
  EXPECT_THROW(parse_pick_method("cfd"), InputError);
}

// The noise window: stated by the record when it can be, else the quiet lead-in.
TEST(PickerNoiseWindow, TriggerThenLeadInThenTheWholeRecord) {
  std::mt19937_64 rng(4);
  std::vector<double> x(20000, 0.0);
  add_white_noise(x, 1.0, rng);
  for (std::size_t k = 12000; k < 12400; ++k) x[k] += 50.0 * std::sin(0.3 * static_cast<double>(k));
  const NoiseWindow stated = noise_window(x, 0.0, 1e-7, {}, 1.1e-3);
  EXPECT_EQ(stated.source, "trigger");
  EXPECT_EQ(stated.noise_end, 11000u - 50u);  // the 5 us guard
  const NoiseWindow lead = noise_window(x, 0.0, 1e-7, {}, std::nullopt);
  EXPECT_EQ(lead.source, "lead-in");
  EXPECT_LE(lead.noise_end, 12000u);
  EXPECT_GT(lead.noise_end, 11900u);
  const std::vector<double> quiet(x.begin(), x.begin() + 10000);
  EXPECT_EQ(noise_window(quiet, 0.0, 1e-7, {}, std::nullopt).source, "whole record");
  const Pick p = pick_arrival(x, 0.0, 1e-7, {});
  ASSERT_TRUE(p.arrival_s);
  EXPECT_NEAR(*p.arrival_s, 1.2e-3, 1e-6);
  PickOptions o;
  o.pre_trigger_s = 0.5e-3;
  EXPECT_EQ(noise_window(x, 0.0, 1e-7, o, 1.1e-3).source, "option");
}

}  // namespace
}  // namespace hvi::dsp
