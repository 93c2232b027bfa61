// The statistics behind the table's hover columns, and the columns themselves.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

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

TEST(SweepReport, HoverErrorsAreShownWithAndWithoutZ) {
  rotorlab::SweepReport r;
  r.seeds = 3;
  r.episode_steps = 500;
  rotorlab::ConfigurationSummary flies, crashes, older;
  flies.label = "flies";
  flies.seeds_complete = 3;
  flies.hover_survival = seed_statistics({1, 1, 0.5});
  flies.hover_error_m = seed_statistics({0.3, 0.2, INFINITY});
  flies.hover_error_xy_m = seed_statistics({0.1, 0.2, INFINITY});
  crashes = flies;
  crashes.label = "crashes";
  crashes.hover_error_m = crashes.hover_error_xy_m = seed_statistics({INFINITY, INFINITY, INFINITY});
  older = flies;
  older.label = "older";  // results written before the xy error was recorded
  older.hover_error_xy_m = seed_statistics({NAN, NAN, NAN});
  r.configurations = {flies, crashes, older};
  const std::string table = rotorlab::report_markdown(r);
  EXPECT_NE(table.find("| Hover error m (mean / median / min) | xy |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 0.250 / 0.250 / 0.200 (2 seeds with survivors) | 0.150 / 0.150 / 0.100 (2 seeds with survivors) |\n"),
            std::string::npos) << table;
  EXPECT_NE(table.find("| crashes | 3/3 | 83 % / 100 % / 50 % | ∞ | ∞ |\n"), std::string::npos) << table;
  EXPECT_NE(table.find("| older | 3/3 | 83 % / 100 % / 50 % | 0.250 / 0.250 / 0.200 (2 seeds with survivors) | – |\n"),
            std::string::npos) << table;
}
