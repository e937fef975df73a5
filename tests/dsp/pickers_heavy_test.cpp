// The pickers' accuracy/cost table (docs/pickers.md): pick error against the
// true onset (dsp/synthetic.hpp) over 200 noise seeds per SNR, and the time per
// pick; plus the 1e7-sample stability case.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "dsp/pickers.hpp"
#include "dsp/synthetic.hpp"

namespace hvi::dsp {
namespace {

TEST(PickerHeavy, AccuracyCostTable) {
  const int seeds = 200;
  std::printf(
      "\n| method | SNR dB | picked | median abs err (us) | p95 abs err (us) | median bias (us) |"
      " mean quality | time per pick (us) |\n|---|---|---|---|---|---|---|---|\n");
  for (auto m : {PickMethod::threshold, PickMethod::sta_lta, PickMethod::aic, PickMethod::hinkley})
    for (double snr : {40.0, 30.0, 20.0, 10.0}) {
      std::vector<double> err, abs_err;
      double q = 0.0, seconds = 0.0;
      for (int i = 0; i < seeds; ++i) {
        LambSignalOptions o;
        o.distance_m = 0.15;
        o.snr_db = snr;
        o.seed = 90000 + static_cast<std::uint64_t>(i);
        const auto sig = synthesize_lamb(o);
        PickOptions po;
        po.method = m;
        const auto t0 = std::chrono::steady_clock::now();
        const Pick p = pick_arrival(sig.noisy, 0.0, o.dt_s, po);
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        q += p.quality / seeds;
        if (!p.arrival_s) continue;
        err.push_back(*p.arrival_s - sig.s0_onset_s);
        abs_err.push_back(std::abs(err.back()));
      }
      std::sort(err.begin(), err.end());
      std::sort(abs_err.begin(), abs_err.end());
      auto at = [](const std::vector<double>& v, double f) {
        return v.empty()
                   ? NAN
                   : v[std::min(v.size() - 1,
                                static_cast<std::size_t>(f * static_cast<double>(v.size())))] *
                         1e6;
      };
      std::printf("| %s | %.0f | %zu/%d | %.3f | %.3f | %+.3f | %.3f | %.1f |\n",
                  to_string(m).c_str(), snr, err.size(), seeds, at(abs_err, 0.5), at(abs_err, 0.95),
                  at(err, 0.5), q, seconds / seeds * 1e6);
      if (snr >= 20.0) {
        EXPECT_EQ(err.size(), static_cast<std::size_t>(seeds));
        EXPECT_LT(at(abs_err, 0.95), 3.0);
      }
    }
}

TEST(PickerHeavy, TenMillionSamples) {
  LambSignalOptions o;
  o.distance_m = 0.15;
  const auto sig = synthesize_lamb(o);
  std::vector<double> x(10'000'000, 0.0);
  std::mt19937_64 rng(3);
  const double sigma = noise_rms_for_snr(sig.s0_peak, 30.0);
  add_white_noise(x, sigma, rng);
  std::vector<double> noise_only = x;
  const std::size_t at = 9'000'000;
  for (std::size_t k = 0; k < sig.s0.size(); ++k) x[at + k] += sig.s0[k] + sig.a0[k];
  for (auto m :
       {PickMethod::threshold, PickMethod::sta_lta, PickMethod::aic, PickMethod::hinkley}) {
    PickOptions po;
    po.method = m;
    const auto t0 = std::chrono::steady_clock::now();
    const Pick p = pick_arrival(x, 0.0, o.dt_s, po);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("1e7 samples %-9s %.2f s\n", to_string(m).c_str(), s);
    ASSERT_TRUE(p.arrival_s) << to_string(m);
    EXPECT_NEAR(*p.arrival_s, 0.9 + sig.s0_onset_s, 2.5e-6) << to_string(m);
    const Pick none = pick_arrival(noise_only, 0.0, o.dt_s, po);
    EXPECT_FALSE(none.arrival_s) << to_string(m);
    EXPECT_EQ(none.quality, 0.0) << to_string(m);
  }
}

}  // namespace
}  // namespace hvi::dsp
