#include "fesctl/model/angle_bins.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace fesctl::model {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(AngleBins, TinyCaseByHand) {
  // Two bins: [0, pi) and [pi, 2 pi). Angles outside [0, 2 pi) are wrapped first
  // (2 pi + 0.5 -> 0.5, -0.5 -> 2 pi - 0.5).
  //   bin 0: 10, 12, 14 (angles 0.1, 2 pi + 0.5, 3.0) -> mean 12, std sqrt((4 + 0 + 4) / 2) = 2
  //   bin 1: 20, 26 (angles 4.0, -0.5)                -> mean 23, std sqrt((9 + 9) / 1) = 4.2426
  const std::vector<double> angle{0.1, 2 * kPi + 0.5, 3.0, 4.0, -0.5};
  const std::vector<double> y{10, 12, 14, 20, 26};
  const AngleBins b = bin_by_angle(angle, y, 2);
  ASSERT_EQ(b.mean.size(), 2u);
  EXPECT_NEAR(b.centre_rad[0], kPi / 2, 1e-15);
  EXPECT_NEAR(b.centre_rad[1], 3 * kPi / 2, 1e-15);
  EXPECT_EQ(b.count[0], 3u);
  EXPECT_EQ(b.count[1], 2u);
  EXPECT_NEAR(b.mean[0], 12.0, 1e-12);
  EXPECT_NEAR(b.std_dev[0], 2.0, 1e-12);
  EXPECT_NEAR(b.mean[1], 23.0, 1e-12);
  EXPECT_NEAR(b.std_dev[1], std::sqrt(18.0), 1e-12);
}

TEST(AngleBins, SingleSampleBinHasZeroStdAndEmptyBinIsAnError) {
  const AngleBins b = bin_by_angle(std::vector<double>{1.0, 4.0}, std::vector<double>{5.0, 7.0}, 2);
  EXPECT_EQ(b.std_dev[0], 0.0);
  EXPECT_EQ(b.mean[1], 7.0);
  try {
    (void)bin_by_angle(std::vector<double>{1.0, 1.5}, std::vector<double>{5.0, 7.0}, 2);
    FAIL() << "an empty bin must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bin 1 of 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)bin_by_angle(std::vector<double>{1.0}, std::vector<double>{1.0, 2.0}, 1),
               std::invalid_argument);
  EXPECT_THROW((void)bin_by_angle(std::vector<double>{1.0}, std::vector<double>{1.0}, 0),
               std::invalid_argument);
}

TEST(AngleBins, RevolutionsOfAWrappedRamp) {
  // 0.3 rad steps, 100 samples -> 99 * 0.3 = 29.7 rad = 4.727 turns, whether wrapped or not
  std::vector<double> wrapped, forward;
  for (int k = 0; k < 100; ++k) {
    forward.push_back(0.3 * k);
    wrapped.push_back(std::fmod(0.3 * k, 2 * kPi));
  }
  EXPECT_NEAR(revolutions_covered(wrapped), 29.7 / (2 * kPi), 1e-12);
  EXPECT_NEAR(revolutions_covered(forward), 29.7 / (2 * kPi), 1e-12);
  EXPECT_EQ(revolutions_covered(std::vector<double>{1.0}), 0.0);
}

}  // namespace
}  // namespace fesctl::model
