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

}  // namespace
}  // namespace fesctl::design
