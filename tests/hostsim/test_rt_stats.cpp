// Order statistics of hostsim's timing summary (hostsim/sim/rt_stats.hpp) against nearest-rank
// values worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

#include "rt_stats.hpp"

using hc::sim::timing_stats;

// 1..100 us in any order: p50 is the 50th value, p99 the 99th, max the 100th.
TEST(RtStats, NearestRankOfOneToHundred) {
    std::vector<int64_t> v;
    for (int i = 1; i <= 100; ++i) v.push_back(i * 1000);
    std::shuffle(v.begin(), v.end(), std::mt19937(7));
    const auto s = timing_stats(v);
    EXPECT_EQ(s.n, 100);
    EXPECT_DOUBLE_EQ(s.p50_us, 50.0);
    EXPECT_DOUBLE_EQ(s.p99_us, 99.0);
    EXPECT_DOUBLE_EQ(s.max_us, 100.0);
}

// One sample: every statistic is that sample. 1000 samples with 11 outliers: p99 lands on the
// plain value only if fewer than 1 % are outliers, so 11 of 1000 puts p99 on an outlier.
TEST(RtStats, SmallAndOutlierSets) {
    const auto one = timing_stats({2500});
    EXPECT_DOUBLE_EQ(one.p50_us, 2.5);
    EXPECT_DOUBLE_EQ(one.p99_us, 2.5);
    EXPECT_DOUBLE_EQ(one.max_us, 2.5);
    std::vector<int64_t> v(1000, 10000);
    for (int i = 0; i < 10; ++i) v[static_cast<size_t>(i)] = 900000;
    EXPECT_DOUBLE_EQ(timing_stats(v).p99_us, 10.0) << "10 outliers of 1000 are the top 1 %";
    v[10] = 900000;
    EXPECT_DOUBLE_EQ(timing_stats(v).p99_us, 900.0) << "11 outliers of 1000 reach p99";
    EXPECT_DOUBLE_EQ(timing_stats(v).max_us, 900.0);
}

TEST(RtStats, NoSamplesIsAnError) {
    EXPECT_THROW(timing_stats({}), std::invalid_argument);
}
