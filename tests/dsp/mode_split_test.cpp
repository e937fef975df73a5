// S0/A0 split of two-face gauges (S0 = (top + bottom) / 2, A0 = (top - bottom) / 2).
#include "dsp/mode_split.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace hvi::dsp {
namespace {

TraceSet sample_set() {
  TraceSet s;
  s.t0_s = 1e-6;
  s.dt_s = 1e-7;
  s.traces = {{"a.top", {3.0, 1.0, -2.0}},
              {"b", {9.0, 9.0, 9.0}},
              {"a.bottom", {1.0, 1.0, 4.0}},
              {"c.top", {5.0, 6.0, 7.0}}};
  return s;
}

TEST(ModeSplit, SplitsExactlyAndOnlyPairs) {
  const auto pairs = split_modes(sample_set());
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].id, "a");
  EXPECT_EQ(pairs[0].s0.id, "a.S0");
  EXPECT_EQ(pairs[0].a0.id, "a.A0");
  EXPECT_EQ(pairs[0].s0.samples, (std::vector<double>{2.0, 1.0, 1.0}));
  EXPECT_EQ(pairs[0].a0.samples, (std::vector<double>{1.0, 0.0, -3.0}));
}

TEST(ModeSplit, FirstArrivalChannelsOnePerGauge) {
  const TraceSet c = first_arrival_channels(sample_set());
  EXPECT_EQ(c.t0_s, 1e-6);
  EXPECT_EQ(c.dt_s, 1e-7);
  ASSERT_EQ(c.traces.size(), 3u);
  EXPECT_EQ(c.traces[0].id, "a");
  EXPECT_EQ(c.traces[0].samples, (std::vector<double>{2.0, 1.0, 1.0}));
  EXPECT_EQ(c.traces[1].id, "b");
  EXPECT_EQ(c.traces[1].samples, (std::vector<double>{9.0, 9.0, 9.0}));
  EXPECT_EQ(c.traces[2].id, "c");  // a lone .top is used as is
  EXPECT_EQ(c.traces[2].samples, (std::vector<double>{5.0, 6.0, 7.0}));
}

TEST(ModeSplit, RejectsMismatchAndDuplicates) {
  TraceSet s = sample_set();
  s.traces[2].samples.push_back(0.0);
  EXPECT_THROW(split_modes(s), InputError);
  s = sample_set();
  s.traces.push_back({"b.top", {1.0, 2.0, 3.0}});  // "b" and "b.top" both map to b
  EXPECT_THROW(first_arrival_channels(s), InputError);
  EXPECT_TRUE(first_arrival_channels(TraceSet{}).traces.empty());
}

}  // namespace
}  // namespace hvi::dsp
