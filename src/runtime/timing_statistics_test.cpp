#include "fesctl/runtime/timing_statistics.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace fesctl::runtime {
namespace {

TEST(RunningStatistic, MatchesTheTwoPassFormulas) {
  // hand / two-pass: x = 1..10 -> mean 5.5, sample variance 110/12 = 9.1666...
  RunningStatistic s;
  for (int i = 1; i <= 10; ++i) s.add(i);
  EXPECT_EQ(s.count, 10);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_NEAR(s.stddev(), std::sqrt(110.0 / 12.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
}

TEST(TimingStatistics, CountsOverruns) {
  TimingStatistics t(0.05);
  t.add_tick(0.0, 0.001);
  t.add_tick(0.01, 0.045);  // 55 ms > 50 ms
  t.add_tick(0.0, 0.06);
  EXPECT_EQ(t.overruns(), 2);
  EXPECT_DOUBLE_EQ(t.compute_s().max, 0.06);
  EXPECT_DOUBLE_EQ(t.lateness_s().max, 0.01);
}

}  // namespace
}  // namespace fesctl::runtime
