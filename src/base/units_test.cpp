#include "fesctl/base/units.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fesctl::base {
namespace {

// Hand values: 60 rpm is one revolution per second, 2π rad/s; 180° is π rad.
TEST(Units, HandValues) {
  EXPECT_DOUBLE_EQ(rpm_to_rad_s(60.0), 2.0 * M_PI);
  EXPECT_DOUBLE_EQ(rad_s_to_rpm(2.0 * M_PI), 60.0);
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), M_PI);
  EXPECT_DOUBLE_EQ(rad_to_deg(M_PI / 2.0), 90.0);
  EXPECT_DOUBLE_EQ(rpm_to_rev_s(40.0), 40.0 / 60.0);
}

// Property: each conversion is the inverse of its partner.
TEST(Units, RoundTrips) {
  for (double x = -500.0; x <= 500.0; x += 7.25) {
    EXPECT_NEAR(rad_s_to_rpm(rpm_to_rad_s(x)), x, 1e-12 * (1.0 + std::abs(x)));
    EXPECT_NEAR(rad_to_deg(deg_to_rad(x)), x, 1e-12 * (1.0 + std::abs(x)));
  }
}

}  // namespace
}  // namespace fesctl::base
