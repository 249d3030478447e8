#include "fesctl/ident/validation.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "fesctl/ident/arx.hpp"
#include "fesctl/ident/filtering.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/synthetic.hpp"

namespace fesctl::ident {
namespace {

TEST(Fit, NrmseByHand) {
  // Hand: y = {1, 2, 3, 4}, mean 2.5, |y - mean| = sqrt(5); y^ = {1, 2, 3, 3}: |err| = 1,
  // fit = 100 (1 - 1/sqrt 5) = 55.2786 %.
  EXPECT_NEAR(fit_percent({1, 2, 3, 4}, {1, 2, 3, 3}), 100.0 * (1.0 - 1.0 / std::sqrt(5.0)), 1e-12);
  EXPECT_DOUBLE_EQ(fit_percent({1, 2, 3, 4}, {1, 2, 3, 4}), 100.0);
  EXPECT_NEAR(fit_percent({9, 1, 2, 3, 4}, {0, 1, 2, 3, 3}, 1), 100.0 * (1.0 - 1.0 / std::sqrt(5.0)), 1e-12);
}

PolynomialModel first_order_arx() {
  PolynomialModel m;
  m.A = Polynomial{1.0, -0.9};
  m.B = Polynomial{0.5};
  m.nk = 1;
  m.Ts_s = 0.05;
  return m;
}

TEST(Prediction, KStepPredictorOfAnArxModelByHand) {
  // ARX y(k) = 0.9 y(k-1) + 0.5 u(k-1) + e: noise model 1/A has h = {1, 0.9, 0.81, ...}.
  // Two-step predictor by hand: y^(k|k-2) = 0.9 y^(k-1|k-2) + 0.5 u(k-1)
  //   = 0.81 y(k-2) + 0.9*0.5 u(k-2) + 0.5 u(k-1).
  const PolynomialModel m = first_order_arx();
  PrbsOptions p;
  p.samples = 500;
  p.hold_samples = 2;
  const Dataset d = simulate_model(m, prbs(p), 0.2, 4);
  const std::vector<double> y2 = m.predict(d, 2);
  for (std::size_t k = 3; k < d.size(); ++k) {
    EXPECT_NEAR(y2[k], 0.81 * d.y()[k - 2] + 0.45 * d.u()[k - 2] + 0.5 * d.u()[k - 1], 1e-12);
  }
  // Horizon 1 is y - eps; a horizon beyond the noise memory equals the simulation once the
  // predictor has forgotten its start (eps = 0 before the first full regressor; 0.9^k).
  const std::vector<double> y1 = m.predict(d, 1);
  const std::vector<double> eps = m.residuals(d);
  for (std::size_t k = 1; k < d.size(); ++k) EXPECT_NEAR(y1[k], d.y()[k] - eps[k], 1e-12);
  const std::vector<double> ysim = m.simulate(d.u());
  const std::vector<double> y400 = m.predict(d, 400);
  for (std::size_t k = 250; k < d.size(); ++k) ASSERT_NEAR(y400[k], ysim[k], 1e-9) << k;
}

TEST(ResidualTests, WhiteResidualsPassColouredOnesFail) {
  const std::vector<double> u = white_noise(2000, 1.0, 1);
  int white_passed = 0;
  for (std::uint32_t s = 0; s < 20; ++s) {
    if (residual_tests(white_noise(2000, 1.0, 50 + s), u).whiteness.passed) ++white_passed;
  }
  // 99 % test: about one failure in 100; 20 trials pass at least 18 times (P > 0.999).
  EXPECT_GE(white_passed, 18);
  const std::vector<double> coloured = detail::filter({1.0}, {1.0, -0.5}, white_noise(2000, 1.0, 7));
  const ResidualTests t = residual_tests(coloured, u);
  EXPECT_FALSE(t.whiteness.passed);
  // r(1) of an AR(1) with pole 0.5 is 0.5 (hand), far outside 2.58/sqrt(2000) = 0.058.
  EXPECT_NEAR(t.whiteness.correlation[0], 0.5, 0.06);
  EXPECT_NEAR(t.whiteness.bound, 2.5758293035489 / std::sqrt(2000.0), 1e-9);
  EXPECT_TRUE(t.input_correlation.passed);
  // Residuals that still contain the input fail the cross-correlation test.
  std::vector<double> leaky = white_noise(2000, 1.0, 8);
  for (std::size_t k = 2; k < leaky.size(); ++k) leaky[k] += 0.2 * u[k - 2];
  const ResidualTests l = residual_tests(leaky, u);
  EXPECT_FALSE(l.input_correlation.passed);
  EXPECT_GT(l.input_correlation.correlation[static_cast<std::size_t>(25 + 2)], l.input_correlation.bound);
}

TEST(Validate, TrueModelPassesOnFreshDataUnderfitModelFails) {
  PolynomialModel truth;
  truth.A = Polynomial{1.0, -1.5, 0.7};
  truth.B = Polynomial{1.0, 0.5};
  truth.nk = 1;
  truth.Ts_s = 0.05;
  PrbsOptions p;
  p.samples = 3000;
  p.hold_samples = 2;
  const Dataset d = simulate_model(truth, prbs(p), 0.5, 12);
  const auto [est, val] = d.split(0.3);
  const Estimate good = arx(est, ModelOrders{2, 1, 0, 0, 0, 1});
  const ValidationReport rg = validate(good.model, val, {}, 3);
  EXPECT_TRUE(rg.tests.whiteness.passed);
  EXPECT_TRUE(rg.tests.input_correlation.passed);
  EXPECT_NEAR(rg.residual_variance, 0.25, 0.04);
  const Estimate under = arx(est, ModelOrders{1, 0, 0, 0, 0, 1});
  const ValidationReport ru = validate(under.model, val, {}, 3);
  EXPECT_FALSE(ru.tests.whiteness.passed);
  EXPECT_LT(ru.fit_percent, rg.fit_percent);
  EXPECT_LT(ru.prediction_fit_percent, rg.prediction_fit_percent);
}

}  // namespace
}  // namespace fesctl::ident
