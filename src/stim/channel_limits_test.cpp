#include "fesctl/stim/channel_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace fesctl::stim {
namespace {

TEST(ChannelLimits, ClampRemovesInvalidAndExcessiveValues) {
  const ChannelLimits limits{100.0, 400.0, 50.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(clamp_pulse({120.0, 500.0}, limits).current_mA, 100.0);
  EXPECT_EQ(clamp_pulse({120.0, 500.0}, limits).pulse_width_us, 400.0);
  EXPECT_EQ(clamp_pulse({nan, nan}, limits).current_mA, 0.0);
  EXPECT_EQ(clamp_pulse({nan, nan}, limits).pulse_width_us, 0.0);
  EXPECT_EQ(clamp_pulse({-5.0, -1.0}, limits).pulse_width_us, 0.0);
  EXPECT_EQ(clamp_pulse({50.0, std::numeric_limits<double>::infinity()}, limits).pulse_width_us, 400.0);
  const ChannelPulse inside = clamp_pulse({50.0, 250.0, devices::PulseMode::doublet}, limits);
  EXPECT_EQ(inside.current_mA, 50.0);
  EXPECT_EQ(inside.pulse_width_us, 250.0);
  EXPECT_EQ(inside.mode, devices::PulseMode::doublet);
}

TEST(ChannelLimits, PropertyClampedPulsesAreAlwaysWithinLimits) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-1e4, 1e4);
  const ChannelLimits limits{90.0, 350.0, 20.0};
  for (int i = 0; i < 10000; ++i) {
    ChannelPulse p{wide(rng), wide(rng)};
    if (i % 97 == 0) p.pulse_width_us = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(within_limits(clamp_pulse(p, limits), limits));
  }
}

TEST(ChannelLimits, ValidateNamesTheField) {
  ChannelLimits limits;
  EXPECT_NO_THROW(limits.validate());
  limits.max_pulse_width_us = -3.0;
  try {
    limits.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_pulse_width_us"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-3"), std::string::npos);
  }
}

}  // namespace
}  // namespace fesctl::stim
