// The statistics behind the table's hover columns.
#include <gtest/gtest.h>

#include <cmath>

#include "core/sweep/sweep_report.hpp"

using rotorlab::seed_statistics;

TEST(SweepReport, SeedStatisticsAreMeanMedianAndMinimum) {
  const auto s = seed_statistics({0.3, 0.1, 0.2, 0.6});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 0.3);
  EXPECT_DOUBLE_EQ(s.median, 0.25);
  EXPECT_DOUBLE_EQ(s.min, 0.1);
  EXPECT_DOUBLE_EQ(seed_statistics({5, 1, 3}).median, 3);
}

TEST(SweepReport, SeedsWithoutAValueAreLeftOut) {
  // A seed whose hover flights all crashed has no position error (infinite).
  const auto s = seed_statistics({INFINITY, 0.2, NAN, 0.4});
  EXPECT_EQ(s.count, 2u);
  EXPECT_DOUBLE_EQ(s.mean, 0.3);
  EXPECT_EQ(seed_statistics({INFINITY}).count, 0u);
}
