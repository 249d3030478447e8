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

namespace fesctl::runtime {
namespace {

// By hand: 1000 values 1, 2, ..., 1000 µs: the 500th smallest is 500 µs, the 990th 990 µs.
// The histogram knows them to within one bin (a factor 10^(1/50), 4.7 %).
TEST(LogHistogram, QuantilesOfAUniformSampleWithinOneBin) {
  LogHistogram h;
  for (int i = 1; i <= 1000; ++i) h.add(i * 1e-6);
  EXPECT_EQ(h.count(), 1000);
  const double bin = std::pow(10.0, 1.0 / LogHistogram::kBinsPerDecade);
  EXPECT_GT(h.quantile(0.5), 500e-6 / bin);
  EXPECT_LT(h.quantile(0.5), 500e-6 * bin);
  EXPECT_GT(h.quantile(0.99), 990e-6 / bin);
  EXPECT_LT(h.quantile(0.99), 990e-6 * bin);
  EXPECT_LE(h.quantile(0.5), h.quantile(0.99));
  EXPECT_EQ(LogHistogram{}.quantile(0.5), 0.0);
}

// Zero, negative and NaN lateness (a clock that woke early) land in the first bin, huge
// values in the last; nothing is lost.
TEST(LogHistogram, OutOfRangeValuesAreKeptAtTheEnds) {
  LogHistogram h;
  h.add(0.0);
  h.add(-1.0);
  h.add(std::nan(""));
  h.add(1e6);
  EXPECT_EQ(h.count(), 4);
  EXPECT_LT(h.quantile(0.75), 2e-6);
  EXPECT_GT(h.quantile(1.0), 50.0);
}

TEST(TimingStatistics, CountsMissedTicksAndPercentiles) {
  TimingStatistics t(0.05);
  for (int i = 0; i < 99; ++i) t.add_tick(100e-6, 1e-6);
  t.add_tick(0.12, 1e-6);  // the slowest 1 %: p99 is still 100 µs, the maximum 120 ms
  t.add_missed(2);
  EXPECT_EQ(t.missed_ticks(), 2);
  EXPECT_NEAR(t.lateness_p50_s(), 100e-6, 5e-6);
  EXPECT_NEAR(t.lateness_p99_s(), 100e-6, 5e-6);
  EXPECT_DOUBLE_EQ(t.lateness_s().max, 0.12);
}

}  // namespace
}  // namespace fesctl::runtime
