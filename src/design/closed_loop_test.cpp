#include "design/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fesctl::design {
namespace {

TEST(StepMetrics, FirstOrderByHand) {
  // y(k) = 1 - 0.9^(k+1): 10 % at k+1 = ln 0.9/ln 0.9 = 1, 90 % at ln 0.1/ln 0.9 = 21.85;
  // hand: rise = (21.854 - 1) samples, no overshoot, 2 % band from k+1 >= 37.13.
  std::vector<double> y(400);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = 1.0 - std::pow(0.9, static_cast<double>(k + 1));
  const StepMetrics m = step_metrics(y, 0.1);
  EXPECT_NEAR(m.final_value, 1.0, 1e-12);
  EXPECT_NEAR(m.overshoot_pct, 0.0, 1e-12);
  // Linear interpolation between samples: 10 % lies between k = 0 (0.1) exactly at k = 0.
  const double k90 = std::log(0.1) / std::log(0.9) - 1.0;  // continuous crossing index
  EXPECT_NEAR(m.rise_time_s, (k90 - 0.0) * 0.1, 0.01);
  EXPECT_NEAR(m.settling_time_s, 37 * 0.1, 0.1001);
}

TEST(StepMetrics, OvershootOfASecondOrderResponse) {
  std::vector<double> y{0.0, 0.5, 1.2, 1.1, 0.98, 1.0, 1.0, 1.0};
  EXPECT_NEAR(step_metrics(y, 1.0).overshoot_pct, 20.0, 1e-9);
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
