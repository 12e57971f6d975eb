// SPDX-License-Identifier: Apache-2.0
// Percentiles of the fixed histogram against a sorted list of the same samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "app/latency_histogram.hpp"

namespace panonav::app {
namespace {

TEST(LatencyHistogram, BinsAndEdges) {
  EXPECT_EQ(LatencyHistogram::bin_of(0.0), 0);
  EXPECT_EQ(LatencyHistogram::bin_of(0.05), 0);
  EXPECT_EQ(LatencyHistogram::bin_of(0.1), 1);
  EXPECT_EQ(LatencyHistogram::bin_of(49.99), 499);
  EXPECT_EQ(LatencyHistogram::bin_of(50.0), 500);
  EXPECT_EQ(LatencyHistogram::bin_of(1999.5), LatencyHistogram::kBins - 2);
  EXPECT_EQ(LatencyHistogram::bin_of(5000.0), LatencyHistogram::kBins - 1);
  EXPECT_DOUBLE_EQ(LatencyHistogram::upper_edge_ms(0), 0.1);
  EXPECT_DOUBLE_EQ(LatencyHistogram::upper_edge_ms(500), 51.0);
  EXPECT_TRUE(std::isinf(LatencyHistogram::upper_edge_ms(LatencyHistogram::kBins - 1)));
}

TEST(LatencyHistogram, PercentilesBoundTheExactOnesFromAbove) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> ms(std::log(20.0), 0.4);  // ~20 ms, a tail to 100+
  LatencyHistogram h;
  std::vector<double> all;
  for (int i = 0; i < 5000; ++i) {
    const double v = ms(rng);
    all.push_back(v);
    h.add(static_cast<std::int64_t>(v * 1e6));
  }
  std::sort(all.begin(), all.end());
  LatencyHistogram::Snapshot s;
  h.snapshot(&s);
  ASSERT_EQ(s.count, 5000u);
  for (double p : {50.0, 90.0, 99.0}) {
    const double exact = all[static_cast<std::size_t>(std::ceil(p / 100 * 5000)) - 1];
    const double got = s.percentile_ms(p);
    // Never under-reported; off by at most one bin (0.1 ms below 50 ms, 1 ms above).
    EXPECT_GE(got, exact - 1e-6) << p;
    EXPECT_LE(got, exact + (exact < 50 ? 0.1 : 1.0)) << p;
  }
  EXPECT_NEAR(s.max_ms, all.back(), 1e-6);
  EXPECT_LE(s.percentile_ms(100), s.max_ms);
}

TEST(LatencyHistogram, DiffGivesOnlyTheInterval) {
  LatencyHistogram h;
  for (int i = 0; i < 100; ++i) h.add(10'000'000);  // 10 ms
  LatencyHistogram::Snapshot a, b;
  h.snapshot(&a);
  for (int i = 0; i < 10; ++i) h.add(30'000'000);  // 30 ms
  h.snapshot(&b);
  const LatencyHistogram::Snapshot d = b.diff(a);
  EXPECT_EQ(d.count, 10u);
  EXPECT_NEAR(d.percentile_ms(50), 30.0, 0.11);  // the upper edge of its 0.1 ms bin
  EXPECT_NEAR(b.percentile_ms(50), 10.0, 0.11);
  EXPECT_EQ(LatencyHistogram::Snapshot{}.percentile_ms(50), 0.0);
  // The interval's maximum is its own, not the run's.
  h.add(90'000'000);
  LatencyHistogram::Snapshot c, e;
  h.snapshot(&c);
  for (int i = 0; i < 5; ++i) h.add(12'000'000);
  h.snapshot(&e);
  EXPECT_NEAR(e.diff(c).max_ms, 12.0, 0.11);
  EXPECT_NEAR(e.max_ms, 90.0, 1e-9);
}

}  // namespace
}  // namespace panonav::app
