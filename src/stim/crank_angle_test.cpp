#include "fesctl/stim/crank_angle.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fesctl::stim {
namespace {

TEST(CrankAngle, WrapMapsIntoOneTurn) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(-0.5), kTwoPi - 0.5, 1e-15);
  EXPECT_NEAR(wrap_angle(3 * kTwoPi + 1.0), 1.0, 1e-12);
  EXPECT_LT(wrap_angle(-1e-18), kTwoPi);  // never returns 2 pi itself
  EXPECT_GE(wrap_angle(-1e-18), 0.0);
}

TEST(CrankAngle, UnitConversions) {
  EXPECT_NEAR(deg_to_rad(180.0), std::numbers::pi, 1e-15);
  EXPECT_NEAR(rad_to_deg(std::numbers::pi / 2), 90.0, 1e-12);
  // 50 rpm = 5.236 rad/s (seed 000 Bild 12 caption: 50 U/min = 5.24 rad/s).
  EXPECT_NEAR(rpm_to_rad_s(50.0), 5.2359877559829887, 1e-12);
  EXPECT_NEAR(rad_s_to_rpm(rpm_to_rad_s(43.3)), 43.3, 1e-12);
}

TEST(CrankAngle, IntervalsRunInTheCyclingDirectionAndMayWrap) {
  // Table 6.1 right quadriceps 55-155 degrees.
  EXPECT_TRUE(in_crank_interval(deg_to_rad(55), deg_to_rad(55), deg_to_rad(155)));
  EXPECT_TRUE(in_crank_interval(deg_to_rad(100), deg_to_rad(55), deg_to_rad(155)));
  EXPECT_FALSE(in_crank_interval(deg_to_rad(155), deg_to_rad(55), deg_to_rad(155)));
  EXPECT_FALSE(in_crank_interval(deg_to_rad(200), deg_to_rad(55), deg_to_rad(155)));
  // Table 6.1 left gluteus 270-0 degrees wraps through zero.
  EXPECT_TRUE(in_crank_interval(deg_to_rad(300), deg_to_rad(270), 0.0));
  EXPECT_TRUE(in_crank_interval(deg_to_rad(359.9), deg_to_rad(270), 0.0));
  EXPECT_FALSE(in_crank_interval(0.0, deg_to_rad(270), 0.0));
  EXPECT_FALSE(in_crank_interval(deg_to_rad(10), deg_to_rad(270), 0.0));
  // Table 5.6 left quadriceps 240-5 degrees; angles given as -350 or 725 degrees work too.
  EXPECT_TRUE(in_crank_interval(deg_to_rad(-357), deg_to_rad(240), deg_to_rad(5)));
  EXPECT_TRUE(in_crank_interval(deg_to_rad(725 - 360 - 1), deg_to_rad(240), deg_to_rad(725)));
  EXPECT_NEAR(rad_to_deg(crank_interval_length(deg_to_rad(240), deg_to_rad(5))), 125.0, 1e-9);
  EXPECT_DOUBLE_EQ(crank_interval_length(1.0, 1.0), 0.0);
  EXPECT_FALSE(in_crank_interval(1.0, 1.0, 1.0));
}

}  // namespace
}  // namespace fesctl::stim
