// The rules of isometric pattern finding on hand-made force curves (golden values by hand).
#include "fesctl/sessions/pattern_finding/isometric_analysis.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace fesctl::sessions {
namespace {

std::vector<IsometricPoint> curve(double start_deg, double step_deg, const std::vector<double>& force,
                                  const std::vector<double>& coactivation = {}) {
  std::vector<IsometricPoint> out;
  for (std::size_t i = 0; i < force.size(); ++i) {
    IsometricPoint p;
    p.angle_deg = wrap_deg(start_deg + step_deg * (static_cast<double>(i) + 0.5));
    p.force_N = force[i];
    p.coactivation = coactivation.empty() ? std::numeric_limits<double>::quiet_NaN() : coactivation[i];
    out.push_back(p);
  }
  return out;
}

TEST(IsometricAnalysis, KeepsTheRunAboveTheFractionOfThePeak) {
  // peak 50 N; 40 % = 20 N: points 2..5 (20, 40, 50, 30) qualify; grid 10 deg from 0
  auto points = curve(0.0, 10.0, {5, 15, 20, 40, 50, 30, 10, -5});
  const KeptInterval k = keep_sub_interval(points, 10.0, 0.4, 0.35);
  ASSERT_TRUE(k.found);
  EXPECT_EQ(k.first, 2u);
  EXPECT_EQ(k.last, 5u);
  EXPECT_EQ(k.peak_index, 4u);
  EXPECT_DOUBLE_EQ(k.peak_force_N, 50.0);
  EXPECT_DOUBLE_EQ(k.start_deg, 20.0);  // point 2 at 25 deg - 5
  EXPECT_DOUBLE_EQ(k.stop_deg, 60.0);   // point 5 at 55 deg + 5
  EXPECT_FALSE(points[1].kept);
  EXPECT_TRUE(points[3].kept);
}

TEST(IsometricAnalysis, CoactivationSplitsTheRunAndTheLongerPartWins) {
  // all forces worthwhile; co-activation 0.5 at point 2 cuts the run into [0,1] and [3,6]
  auto points = curve(300.0, 20.0, {30, 40, 50, 45, 40, 35, 30}, {0.1, 0.1, 0.5, 0.2, 0.2, 0.3, 0.34});
  const KeptInterval k = keep_sub_interval(points, 20.0, 0.4, 0.35);
  ASSERT_TRUE(k.found);
  EXPECT_EQ(k.first, 3u);
  EXPECT_EQ(k.last, 6u);
  // point 3 at 300 + 70 = 10 deg (wrapped), point 6 at 300 + 130 = 70 deg
  EXPECT_DOUBLE_EQ(k.start_deg, 0.0);
  EXPECT_DOUBLE_EQ(k.stop_deg, 80.0);
}

TEST(IsometricAnalysis, EqualRunsPreferThePeakAndNoPositiveForceFindsNothing) {
  auto points = curve(0.0, 10.0, {30, 30, 0, 30, 50});
  const KeptInterval k = keep_sub_interval(points, 10.0, 0.5, 1.0);  // 25 N: runs [0,1] and [3,4]
  EXPECT_EQ(k.first, 3u);
  EXPECT_EQ(k.last, 4u);
  auto negative = curve(0.0, 10.0, {-3, -1, -2});
  EXPECT_FALSE(keep_sub_interval(negative, 10.0, 0.4, 0.35).found);
  std::vector<IsometricPoint> none;
  EXPECT_THROW(keep_sub_interval(none, 10.0, 0.4, 0.35), std::invalid_argument);
}

TEST(IsometricAnalysis, ForceCurrentLineAndEvenedCurrent) {
  // F(90) = 60 N, F(67.5) = 40 N: s = 20 / 22.5 = 0.888889 N/mA, I_0 = 90 - 60 / s = 22.5 mA
  const ForceCurrentLine line = force_current_line(90.0, 60.0, 67.5, 40.0);
  ASSERT_TRUE(line.valid);
  EXPECT_NEAR(line.slope_N_per_mA, 20.0 / 22.5, 1e-12);
  EXPECT_NEAR(line.threshold_mA, 22.5, 1e-12);
  // 50 N: I = 22.5 + 50 / 0.888889 = 78.75 mA; the line's own points come back
  EXPECT_NEAR(*current_for_force(line, 50.0, 120.0), 78.75, 1e-9);
  EXPECT_NEAR(*current_for_force(line, 60.0, 120.0), 90.0, 1e-9);
  EXPECT_NEAR(*current_for_force(line, 200.0, 120.0), 120.0, 1e-12);  // limited
  EXPECT_FALSE(force_current_line(90.0, 10.0, 60.0, 20.0).valid);     // less force with more current
  EXPECT_FALSE(current_for_force(force_current_line(90.0, 10.0, 90.0, 10.0), 5.0, 120.0).has_value());
}

TEST(IsometricAnalysis, SpansWrapThroughZero) {
  EXPECT_DOUBLE_EQ(span_deg(270.0, 0.0), 90.0);
  EXPECT_DOUBLE_EQ(span_deg(10.0, 190.0), 180.0);
  EXPECT_DOUBLE_EQ(wrap_deg(-5.0), 355.0);
}

}  // namespace
}  // namespace fesctl::sessions
