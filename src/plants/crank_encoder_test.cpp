#include "fesctl/plants/crank_encoder.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::plants {
namespace {

TEST(CrankEncoder, QuantisesToTenBits) {
  CrankEncoder e(10, 0.01, 5, 0.05);
  const double q = stim::kTwoPi / 1024.0;  // 0.3516 degrees
  EXPECT_NEAR(e.resolution_rad(), q, 1e-15);
  e.sample(3.5 * q);
  EXPECT_NEAR(e.angle_rad(), 3.0 * q, 1e-15);
  e.sample(-0.5 * q);  // just below zero: code 1023
  EXPECT_NEAR(e.angle_rad(), 1023.0 * q, 1e-12);
}

TEST(CrankEncoder, CadenceConvergesAtConstantSpeedAcrossTheWrap) {
  // 50 rpm = 5.236 rad/s for 3 s at 100 Hz, through several wraps. Window 50 ms: the raw
  // estimate is within one code per window, q / 0.05 s = 0.70 rad/s (6.7 rpm), and the
  // low-pass filter averages it; the mean is exact up to the quantisation of the ends.
  CrankEncoder e(10, 0.01, 5, 0.05);
  const double w = stim::rpm_to_rad_s(50.0);
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 300; ++k) {
    e.sample(1.0 + w * 0.01 * k);
    if (k > 100) {
      EXPECT_NEAR(e.cadence_rad_s(), w, 0.35);
      sum += e.cadence_rad_s();
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, w, 0.01);
  // Backwards pedalling gives a negative cadence.
  for (int k = 0; k < 100; ++k) e.sample(10.0 - w * 0.01 * k);
  EXPECT_NEAR(e.cadence_rad_s(), -w, 0.35);
}

TEST(CrankEncoder, ResetPrimesTheFilterAndSamplingAllocatesNothing) {
  CrankEncoder e(10, 0.01, 5, 0.05);
  e.reset(2.0, 4.0);
  EXPECT_EQ(e.cadence_rad_s(), 4.0);
  fesctl::testing::AllocationCounter counter;
  for (int k = 1; k < 100; ++k) e.sample(2.0 + 4.0 * 0.01 * k);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_NEAR(e.cadence_rad_s(), 4.0, 0.35);
  EXPECT_THROW(CrankEncoder(10, 0.01, 0, 0.05), std::invalid_argument);
  EXPECT_THROW(CrankEncoder(2, 0.01, 5, 0.05), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::plants
