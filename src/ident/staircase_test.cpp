#include "fesctl/ident/staircase.hpp"

#include <gtest/gtest.h>

namespace fesctl::ident {
namespace {

TEST(Staircase, LevelsHoldAndRamps) {
  StaircaseOptions o;
  o.start = 50;
  o.step = 10;
  o.levels = 3;
  o.hold_samples = 4;
  o.ramp_samples = 2;
  const std::vector<double> s = staircase(o);
  // Hand: level 0 = 50 (no ramp from below), level 1 ramps 55, 60, level 2 ramps 65, 70.
  const std::vector<double> expected{50, 50, 50, 50, 55, 60, 60, 60, 65, 70, 70, 70};
  ASSERT_EQ(s.size(), expected.size());
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_DOUBLE_EQ(s[i], expected[i]) << i;
  o.ramp_samples = 5;
  EXPECT_THROW(staircase(o), std::invalid_argument);
}

TEST(Ramp, LinearAndInclusive) {
  const std::vector<double> r = ramp(0.0, 500.0, 6);
  ASSERT_EQ(r.size(), 6u);
  EXPECT_DOUBLE_EQ(r[1], 100.0);
  EXPECT_DOUBLE_EQ(r[5], 500.0);
  EXPECT_THROW(ramp(0, 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ident
