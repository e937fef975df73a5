// Records on one grid: exact integer offsets, band-limited fractional ones,
// continuous-mode joins, and the errors for records that cannot share a grid.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "dsp/records.hpp"

namespace hvi::dsp {
namespace {

std::vector<double> tone(double f_over_fs, double phase, std::size_t n, double t_offset = 0.0) {
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k)
    x[k] =
        std::sin(2.0 * std::numbers::pi * f_over_fs * (static_cast<double>(k) + t_offset) + phase);
  return x;
}

// The Kaiser-windowed sinc reproduces a tone between samples to 1e-3 of its
// amplitude up to 0.35 fs (3e-4 up to 0.1 fs), away from the record's ends.
TEST(Records, FractionalShiftIsBandLimitedInterpolation) {
  for (double f : {0.02, 0.1, 0.2, 0.35}) {
    for (double frac : {0.25, 0.5, -0.37}) {
      const auto x = tone(f, 0.3, 400);
      const auto y = fractional_shift(x, frac);
      const auto exact = tone(f, 0.3, 400, frac);
      double err = 0.0;
      for (std::size_t k = 40; k < 360; ++k) err = std::max(err, std::abs(y[k] - exact[k]));
      EXPECT_LT(err, f <= 0.1 ? 3e-4 : 1e-3) << f << " " << frac;
    }
  }
  const std::vector<double> dc(50, 2.0);
  for (double v : fractional_shift(dc, 0.5)) EXPECT_NEAR(v, 2.0, 1e-12);
}

TEST(Records, ChannelsHalfASampleApartShareOneGrid) {
  const double dt = 2e-7;
  Record a{"ch1", 0.0, dt, 10e-6, tone(0.05, 0.0, 1000)};
  // b starts half a sample and 7 samples later: its samples sit between a's.
  Record b{"ch2", 7.5 * dt, dt, 20e-6, tone(0.05, 0.0, 1000, 7.5)};
  const TraceSet set = assemble_records({a, b});
  EXPECT_NEAR(set.t0_s, 7.5 * dt, 1e-18);
  EXPECT_EQ(set.samples(), 992u);
  ASSERT_EQ(set.traces.size(), 2u);
  // ch2 defines the grid and is copied; ch1 is resampled onto it.
  for (std::size_t k = 0; k < set.samples(); ++k) ASSERT_EQ(set.traces[1].samples[k], b.samples[k]);
  for (std::size_t k = 20; k + 20 < set.samples(); ++k)
    ASSERT_NEAR(set.traces[0].samples[k], set.traces[1].samples[k], 3e-4) << k;
  EXPECT_EQ(set.traces[0].trigger_s, 10e-6);
}

TEST(Records, ContinuousPiecesJoinAndGapsAreErrors) {
  const double dt = 1e-6;
  Record p1{"ch1", 0.0, dt, std::nullopt, std::vector<double>(100, 1.0)};
  Record p2{"ch1", 100 * dt, dt, std::nullopt, std::vector<double>(50, 2.0)};
  const TraceSet set = assemble_records({p2, p1});
  ASSERT_EQ(set.traces.size(), 1u);
  ASSERT_EQ(set.samples(), 150u);
  EXPECT_EQ(set.traces[0].samples[99], 1.0);
  EXPECT_EQ(set.traces[0].samples[100], 2.0);
  Record gap{"ch1", 200 * dt, dt, std::nullopt, std::vector<double>(50, 2.0)};
  EXPECT_THROW(assemble_records({p1, gap}), InputError);
  Record late{"ch2", 500 * dt, dt, std::nullopt, std::vector<double>(50, 2.0)};
  EXPECT_THROW(assemble_records({p1, late}), InputError);  // no common span
  Record rate{"ch2", 0.0, 2 * dt, std::nullopt, std::vector<double>(50, 2.0)};
  EXPECT_THROW(assemble_records({p1, rate}), InputError);
  Record nan{"ch2", 0.0, dt, std::nullopt, std::vector<double>(50, std::nan(""))};
  EXPECT_THROW(assemble_records({p1, nan}), InputError);
  EXPECT_THROW(assemble_records({}), InputError);
}

}  // namespace
}  // namespace hvi::dsp
