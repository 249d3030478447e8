#include "fesctl/design/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fesctl::design {
namespace {

TEST(ClosedLoop, ReferenceStepOfAFirstOrderLoopByHand) {
  // Plant 0.1 q^-1 (A = 1), R = 1 - q^-1, S = T = 1: P = 1 - 0.9 q^-1,
  // T_r = 0.1 q^-1/(1 - 0.9 q^-1), y(k) = 1 - 0.9^k.
  // hand: 10 % at k = 1, 90 % at k = ln 0.1/ln 0.9 = 21.85 (interpolated 21.86), Ts = 0.1.
  const model::TransferFunction plant(poly::Polynomial{0.1}, poly::Polynomial{1.0}, 1, 0.1);
  RstPolynomials rst;
  rst.R = poly::Polynomial{1.0, -1.0};
  rst.S = poly::Polynomial{1.0};
  rst.T = poly::Polynomial{1.0};
  const StepMetrics m = ClosedLoop(plant, rst).reference_step();
  EXPECT_NEAR(m.final_value, 1.0, 1e-12);
  EXPECT_NEAR(m.overshoot_pct, 0.0, 1e-12);
  EXPECT_NEAR(m.rise_time_s, (21.854 - 1.0) * 0.1, 0.01);
}

TEST(ClosedLoop, ProportionalLoopByHand) {
  // Plant 0.5 q^-1/(1 - 0.5 q^-1), controller R = 1, S = T = 1: P = 1 - 0.5 q^-1 + 0.5 q^-1 = 1
  // (dead beat), S = A/1, T = 0.5 q^-1, L = 0.5 q^-1/(1 - 0.5 q^-1).
  const model::TransferFunction plant(poly::Polynomial{0.5}, poly::Polynomial{1.0, -0.5}, 1, 1.0);
  RstPolynomials rst;
  rst.R = poly::Polynomial{1.0};
  rst.S = poly::Polynomial{1.0};
  rst.T = poly::Polynomial{1.0};
  const ClosedLoop loop(plant, rst);
  EXPECT_TRUE(poly::approx_equal(loop.characteristic(), poly::Polynomial{1.0, 0.0}, 1e-15));
  EXPECT_TRUE(loop.stable());
  const FrequencyPoint f = loop.at(std::numbers::pi);
  // hand at w = pi (q^-1 = -1): S = 1.5, T = -0.5, L = -0.5/1.5
  EXPECT_NEAR(f.S.real(), 1.5, 1e-12);
  EXPECT_NEAR(f.T.real(), -0.5, 1e-12);
  EXPECT_NEAR((f.S + f.T).real(), 1.0, 1e-12);  // (2.13)
  const Margins m = loop.margins();
  // |L| = 0.5/|1 - 0.5 e^-jw| <= 1 everywhere: no gain crossover; phase crossover at pi with
  // |L| = 1/3 -> gm = 3; max |S| = 1.5 at pi.
  EXPECT_NEAR(m.gain, 3.0, 1e-9);
  EXPECT_TRUE(std::isinf(m.phase_deg));
  EXPECT_NEAR(m.max_sensitivity, 1.5, 1e-9);
}

TEST(ClosedLoop, IntegratorLoopMarginsByHand) {
  // L = k q^-1/(1 - q^-1) with k = 0.5: |L| = 1 where |e^{jw} - 1| = 0.5 -> w = 2 asin(0.25);
  // arg L = -pi/2 - w/2 + ... hand: L(e^jw) = k/(e^{jw} - 1), arg = -(pi/2 + w/2),
  // pm = pi/2 - w/2; phase crossover at w = pi with |L| = k/2 -> gm = 4.
  const model::TransferFunction plant(poly::Polynomial{0.5}, poly::Polynomial{1.0, -1.0}, 1, 1.0);
  RstPolynomials rst;
  rst.S = poly::Polynomial{1.0};
  rst.T = poly::Polynomial{1.0};
  const Margins m = ClosedLoop(plant, rst).margins();
  const double wgc = 2.0 * std::asin(0.25);
  EXPECT_NEAR(m.w_gain_crossover_rad_s, wgc, 1e-9);
  EXPECT_NEAR(m.phase_deg, (std::numbers::pi / 2 - wgc / 2) * 180 / std::numbers::pi, 1e-7);
  EXPECT_NEAR(m.delay_s, (std::numbers::pi / 2 - wgc / 2) / wgc, 1e-7);
  EXPECT_NEAR(m.gain, 4.0, 1e-9);
}

// Golden values for unity_feedback_margins: margins_golden_scipy.py beside this file (scipy
// 1.10), a second method — L(e^jwTs) on a uniform grid of 2,000,001 frequencies in (0, pi/Ts]
// (not the log grid of margins()), crossings refined by brentq, the peak of |S| by
// minimize_scalar.
TEST(UnityFeedbackMargins, FirstOrderLoopWithDelayMatchesScipy) {
  // L = 0.2 q^-3/(1 - 0.9 q^-1), Ts = 0.05 s (dc gain 2: both crossovers exist).
  const model::TransferFunction L(poly::Polynomial{0.2}, poly::Polynomial{1.0, -0.9}, 3, 0.05);
  const Margins m = unity_feedback_margins(L);
  EXPECT_NEAR(m.gain, 3.23292805, 1e-6);
  EXPECT_NEAR(m.w_phase_crossover_rad_s, 13.73556397, 1e-6);
  EXPECT_NEAR(m.phase_deg, 93.67369067, 1e-6);
  EXPECT_NEAR(m.w_gain_crossover_rad_s, 3.656574335, 1e-6);
  EXPECT_NEAR(m.delay_s, 0.4471163923, 1e-7);
  EXPECT_NEAR(m.max_sensitivity, 1.51290168, 1e-7);
  EXPECT_NEAR(m.w_max_sensitivity_rad_s, 11.26742947, 1e-4);  // flat peak: w is less sharp than |S|
}

TEST(UnityFeedbackMargins, ModelM1HasNoGainCrossover) {
  // M1 (at 2002 Tabelle 2): 0.0035 q^-3/(1 - 0.985 q^-1), |L| <= 0.233 < 1 everywhere, so the
  // phase and delay margins do not exist (+inf). Golden values: scipy as above.
  const model::TransferFunction L(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
  const Margins m = unity_feedback_margins(L);
  EXPECT_NEAR(m.gain, 177.7714491, 1e-5);
  EXPECT_NEAR(m.w_phase_crossover_rad_s, 12.74953636, 1e-6);
  EXPECT_TRUE(std::isinf(m.phase_deg));
  EXPECT_TRUE(std::isinf(m.delay_s));
  EXPECT_NEAR(m.max_sensitivity, 1.007610972, 1e-8);
  EXPECT_NEAR(m.w_max_sensitivity_rad_s, 5.82863821, 1e-3);
}

TEST(UnityFeedbackMargins, AgreesWithTheRstLoopItStandsFor) {
  // Property: unity feedback is the RST loop R = S = T = 1 (ProportionalLoopByHand's loop,
  // whose L(pi) = -1/3 gives the gain margin 3 at the Nyquist frequency by hand, max|S| = 1.5).
  const model::TransferFunction plant(poly::Polynomial{0.5}, poly::Polynomial{1.0, -0.5}, 1, 1.0);
  const Margins m = unity_feedback_margins(plant);
  EXPECT_NEAR(m.gain, 3.0, 1e-9);
  EXPECT_NEAR(m.w_phase_crossover_rad_s, std::numbers::pi, 1e-9);
  EXPECT_TRUE(std::isinf(m.phase_deg));
  EXPECT_NEAR(m.max_sensitivity, 1.5, 1e-9);
}

}  // namespace
}  // namespace fesctl::design
