#include "heliotrope/stats/statistics.h"

#include <gtest/gtest.h>

namespace heliotrope::stats {
namespace {

TEST(StatisticsTest, WilsonIntervalMatchesTheClosedForm) {
  // 10/10: [n/(n + z²), 1]; 0/10: [0, z²/(n + z²)]; z = 1.959964.
  const double z2 = 1.959963984540054 * 1.959963984540054;
  const Proportion all = WilsonInterval(10, 10);
  EXPECT_NEAR(all.low, 10.0 / (10.0 + z2), 1e-12);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  const Proportion none = WilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, z2 / (10.0 + z2), 1e-12);
  const Proportion half = WilsonInterval(50, 100);  // symmetric about 0.5
  EXPECT_NEAR(half.low + half.high, 1.0, 1e-12);
  EXPECT_NEAR(half.high, 0.596168, 1e-6);  // (0.5 + z²/2n ± z√(1/4n + z²/4n²)) / (1 + z²/n)
  const Proportion ten_thousand = WilsonInterval(10000, 10000);
  EXPECT_NEAR(ten_thousand.low, 0.99962, 1e-5);
}

TEST(StatisticsTest, PercentilesInterpolateLikeNumpy) {
  // numpy.percentile([1, 2, 3, 4, 10], [50, 95, 99]) = 3, 8.8, 9.76
  const Distribution d = Describe({10, 2, 4, 1, 3});
  EXPECT_EQ(d.count, 5);
  EXPECT_DOUBLE_EQ(d.mean, 4.0);
  EXPECT_DOUBLE_EQ(d.median, 3.0);
  EXPECT_NEAR(d.p95, 8.8, 1e-12);
  EXPECT_NEAR(d.p99, 9.76, 1e-12);
  EXPECT_DOUBLE_EQ(d.max, 10.0);
  EXPECT_EQ(Describe({}).count, 0);
}

TEST(StatisticsTest, QuantilesReachTheEndsAndInterpolateBetweenOrderStatistics) {
  // numpy.quantile([1, 2, 3, 4, 10], [0, 0.25, 0.6, 1]) = 1, 2, 3.4, 10
  const std::vector<double> sorted = {1, 2, 3, 4, 10};
  EXPECT_DOUBLE_EQ(Quantile(sorted, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(sorted, 0.25), 2.0);
  EXPECT_NEAR(Quantile(sorted, 0.6), 3.4, 1e-12);
  EXPECT_DOUBLE_EQ(Quantile(sorted, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(Quantile({7.5}, 0.95), 7.5);  // one value: every quantile is it
}

}  // namespace
}  // namespace heliotrope::stats
