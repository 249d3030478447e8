#include "fesctl/model/step_info.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace fesctl::model {
namespace {

// Cycling models M1 and M2 (at 2002 Tabelle 2 / thesis Table 6.2), Ts = 50 ms, nk = 3.
// Golden: Octave control step(tf([0 0 0 b],[1 a 0 0],0.05), 60) with the 10/90 % crossings
// and the 2 % band entry interpolated linearly (Octave has no stepinfo); equal to the
// continuous formula tau ln 9 with tau = -Ts/ln(pole) to 3e-4 s.
TEST(StepInfo, SeedModelM1) {
  const TransferFunction m1(Polynomial{0.0035}, Polynomial{1.0, -0.985}, 3, 0.05);
  const StepInfo s = step_info(m1);
  EXPECT_NEAR(s.rise_time_s, 7.269088598, 1e-8);
  EXPECT_NEAR(s.settling_time_s, 13.0420803, 1e-6);
  EXPECT_EQ(s.overshoot_pct, 0.0);
  EXPECT_NEAR(s.y_final, 0.0035 / 0.015, 1e-12);
  EXPECT_TRUE(s.settled);
  // Paper prints 7.29 s: the formula gives tau ln 9 = 3.30827 * 2.19722 = 7.2691 s.
  EXPECT_NEAR(s.rise_time_s, dominant_time_constant_s(m1) * std::log(9.0), 1e-3);
  EXPECT_NEAR(dominant_time_constant_s(m1), 3.30827036, 1e-8);
}

// The printed 4.38 s for M2 does not follow from its own model: tau = -0.05/ln 0.968 =
// 1.5374 s, 10-90 % rise time tau ln 9 = 3.378 s (Octave as above: 3.377917027 s).
TEST(StepInfo, SeedModelM2RiseTimeFollowsTheFormulaNotThePrint) {
  const TransferFunction m2(Polynomial{0.0039}, Polynomial{1.0, -0.968}, 3, 0.05);
  const StepInfo s = step_info(m2);
  EXPECT_NEAR(s.rise_time_s, 3.377917027, 1e-8);
  EXPECT_NEAR(s.rise_time_s, -0.05 / std::log(0.968) * std::log(9.0), 1e-3);
  EXPECT_GT(std::abs(s.rise_time_s - 4.38), 0.9);
  EXPECT_NEAR(s.settling_time_s, 6.114371005, 1e-6);
  EXPECT_NEAR(s.y_final, 0.121875, 1e-12);
}

// Golden: scipy lfilter([0,0.2],[1,-1.5,0.7],ones(200)), interpolated as MATLAB stepinfo;
// hand: 10 % between k=0 (0) and k=1 (0.2) -> 0.5 s, 90 % between 0.81 and 1.065 -> 3.3529 s.
TEST(StepInfo, UnderdampedOvershoot) {
  const TransferFunction g(Polynomial{0.2}, Polynomial{1.0, -1.5, 0.7}, 1, 1.0);
  const StepInfo s = step_info(g);
  EXPECT_NEAR(s.rise_time_s, 2.8529411764705888, 1e-12);
  EXPECT_NEAR(s.settling_time_s, 21.563422541706245, 1e-9);
  EXPECT_NEAR(s.overshoot_pct, 30.02499999999999, 1e-9);
  EXPECT_NEAR(s.peak, 1.30025, 1e-12);
  EXPECT_NEAR(s.peak_time_s, 6.0, 0.0);
}

TEST(StepInfo, NegativeGainAndUndershoot) {
  // Hand: y = -1, -1, ... (static gain -1, no delay): instant rise, no overshoot.
  const StepInfo s = step_info(std::vector<double>{-1.0, -1.0, -1.0}, 0.1, -1.0);
  EXPECT_EQ(s.rise_time_s, 0.0);
  EXPECT_EQ(s.settling_time_s, 0.0);
  // Non-minimum phase dip to -0.2 then rise to 1 (hand): 20 % undershoot.
  const StepInfo u = step_info(std::vector<double>{0.0, -0.2, 0.5, 1.0, 1.0, 1.0}, 1.0, 1.0);
  EXPECT_NEAR(u.undershoot_pct, 20.0, 1e-12);
  // Settling crosses the band between k = 2 (error 0.5) and k = 3 (0): 2 + 0.48/0.5 = 2.96 s.
  EXPECT_NEAR(u.settling_time_s, 2.96, 1e-12);
}

TEST(StepInfo, RejectsBadInput) {
  EXPECT_THROW(step_info(std::vector<double>{}, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(step_info(std::vector<double>{0.0, 1.0}, -0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(step_info(std::vector<double>{0.0, std::nan("")}, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(step_info(std::vector<double>{0.0, 0.5}, 0.1, 1.0), std::invalid_argument);  // never 90 %
  StepInfoOptions bad;
  bad.rise_low = 0.95;
  EXPECT_THAT([&] { bad.validate(); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("rise_low")));
  const TransferFunction unstable(Polynomial{1.0}, Polynomial{1.0, -1.1}, 0, 0.1);
  EXPECT_THROW(step_info(unstable), std::domain_error);
  EXPECT_THROW(dominant_time_constant_s(unstable), std::domain_error);
}

}  // namespace
}  // namespace fesctl::model
