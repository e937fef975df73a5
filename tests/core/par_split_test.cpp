// par::split_by_weight, the split every rank computes alike (par/comm.hpp), and the one-rank
// Comm that serial runs use.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "par/comm.hpp"

namespace hvi::par {
namespace {

TEST(ParSplit, EqualWeightsSplitEvenly) {
  const std::vector<double> w(12, 1.0);
  EXPECT_EQ(split_by_weight(w, 3), (std::vector<std::size_t>{0, 4, 8, 12}));
  EXPECT_EQ(split_by_weight(w, 1), (std::vector<std::size_t>{0, 12}));
}

TEST(ParSplit, HeavyItemsGetFewerNeighbours) {
  // A heavy half (weight 3) and a light half (weight 1): total 16, the cut at 8.
  const std::vector<double> w{3, 3, 3, 3, 1, 1, 1, 1};
  const auto b = split_by_weight(w, 2);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[1], 3u);  // 9 of 16 on the first rank: the first prefix that reaches half
  EXPECT_EQ(b[2], 8u);
}

TEST(ParSplit, SharesSetEachRangesPartOfTheTotal) {
  const std::vector<double> w(12, 1.0);
  const std::vector<double> quarter_rest{0.25, 0.75};
  EXPECT_EQ(split_by_shares(w, quarter_rest), (std::vector<std::size_t>{0, 3, 12}));
  const std::vector<double> thirds{1.0 / 3, 1.0 / 3, 1.0 / 3};
  EXPECT_EQ(split_by_shares(w, thirds), (std::vector<std::size_t>{0, 4, 8, 12}));
  const std::vector<double> none_first{0.0, 0.5, 0.5};
  EXPECT_EQ(split_by_shares(w, none_first), (std::vector<std::size_t>{0, 0, 6, 12}));
  const std::vector<double> none_last{0.5, 0.5, 0.0};
  EXPECT_EQ(split_by_shares(w, none_last), (std::vector<std::size_t>{0, 6, 12, 12}));
  // No weight at all: every range but the last is empty, and every item is still in one.
  const std::vector<double> zero(5, 0.0), halves{0.5, 0.5};
  EXPECT_EQ(split_by_shares(zero, halves), (std::vector<std::size_t>{0, 0, 5}));
  const std::vector<double> negative{1.5, -0.5}, nan{0.5, std::nan("")};
  EXPECT_THROW(split_by_shares(w, negative), std::invalid_argument);
  EXPECT_THROW(split_by_shares(w, nan), std::invalid_argument);
}

TEST(ParSplit, RangesCoverEveryItemOnceAndAreOrdered) {
  std::vector<double> w;
  for (int i = 0; i < 101; ++i) w.push_back(1.0 + (i % 7));
  for (int parts : {1, 2, 3, 5, 8}) {
    const auto b = split_by_weight(w, parts);
    ASSERT_EQ(b.size(), static_cast<std::size_t>(parts) + 1);
    EXPECT_EQ(b.front(), 0u);
    EXPECT_EQ(b.back(), w.size());
    for (std::size_t r = 0; r + 1 < b.size(); ++r) EXPECT_LE(b[r], b[r + 1]);
    // Balanced within one item's weight (at most 7) of the mean share.
    const double mean = [&] {
      double t = 0;
      for (double x : w) t += x;
      return t / parts;
    }();
    for (std::size_t r = 0; r + 1 < b.size(); ++r) {
      double share = 0;
      for (std::size_t i = b[r]; i < b[r + 1]; ++i) share += w[i];
      EXPECT_NEAR(share, mean, 7.0) << parts << " parts, range " << r;
    }
  }
  EXPECT_THROW(split_by_weight(w, 0), std::invalid_argument);
}

TEST(ParComm, OneRankCopiesAndReducesToItself) {
  const Comm one;
  EXPECT_TRUE(one.serial());
  const std::vector<double> mine{1.5, -2.0, 3.25};
  std::vector<double> all(3);
  const std::vector<std::size_t> counts{3};
  one.allgatherv(mine, counts, all);
  EXPECT_EQ(all, mine);
  EXPECT_EQ(one.bit_or(5u), 5u);
  EXPECT_EQ(one.sum(2.5), 2.5);
  const std::vector<std::size_t> wrong{2};
  EXPECT_THROW(one.allgatherv(mine, wrong, all), std::invalid_argument);
  // The halo's collectives (sim/sph/halo.hpp) on one rank: reductions leave the values, the
  // personalised exchange receives nothing, a broadcast returns the text.
  std::vector<double> v{3.0, -1.0};
  one.min_in_place(v), one.max_in_place(v), one.sum_in_place(v);
  EXPECT_EQ(v, (std::vector<double>{3.0, -1.0}));
  std::vector<double> received{9.0};
  std::vector<std::size_t> received_counts;
  const std::vector<std::size_t> none{0};
  one.alltoallv({}, none, received, received_counts);
  EXPECT_TRUE(received.empty());
  EXPECT_EQ(received_counts, (std::vector<std::size_t>{0}));
  const std::vector<std::size_t> to_itself{1};
  EXPECT_THROW(one.alltoallv(mine, to_itself, received, received_counts), std::invalid_argument);
  EXPECT_EQ(one.broadcast("step 7, particle 3", 0), "step 7, particle 3");
}

}  // namespace
}  // namespace hvi::par
