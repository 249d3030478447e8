#include "fesctl/ident/identify.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/synthetic.hpp"

namespace fesctl::ident {
namespace {

// A pulse-width -> cadence test as the isotonic session records it: thesis §6.3.1 ARMAX,
// first order, nk = 3 at Ts = 50 ms; cadence offset 45 rpm and a fatigue drift; the first
// second is the start-up transient.
Dataset cadence_test(std::uint32_t seed) {
  PolynomialModel truth;
  truth.structure = ModelStructure::armax;
  truth.A = Polynomial{1.0, -0.95};
  truth.B = Polynomial{0.01};
  truth.C = Polynomial{1.0, 0.5};
  truth.nk = 3;
  truth.Ts_s = 0.05;
  PrbsOptions p;
  p.samples = 3000;
  p.hold_samples = 20;
  p.mean = 0.0;
  p.amplitude = 50.0;
  p.seed = seed;
  const std::vector<double> du = prbs(p);
  const Dataset dev = simulate_model(truth, du, 0.1, seed + 100);
  std::vector<double> u(du), y(dev.y());
  for (std::size_t k = 0; k < u.size(); ++k) {
    u[k] += 250.0;
    y[k] += 45.0 + 0.01 / 0.05 * 250.0 - 0.001 * static_cast<double>(k);
  }
  return Dataset(u, y, 0.05, {"pulse_width", "us"}, {"cadence", "rpm"});
}

TEST(Identify, ArmaxPipelineFindsDelayAndModel) {
  IdentifyOptions o;
  o.structure = ModelStructure::armax;
  o.orders = ModelOrders{1, 0, 1, 0, 0, 0};
  o.auto_delay = true;
  o.detrend = Detrend::linear;
  o.transient_s = 1.0;
  o.validation_fraction = 0.3;
  const Identification r = identify(cadence_test(4), o);
  EXPECT_EQ(r.orders.nk, 3);
  ASSERT_TRUE(r.delay.has_value());
  EXPECT_TRUE(r.validated_on_fresh_data);
  EXPECT_EQ(r.estimation_data.size() + r.validation_data.size(), 3000u - 20u);
  const Estimate& e = r.estimate;
  EXPECT_NEAR(e.model.A[1], -0.95, 3.0 * e.std_dev.A[1]);
  EXPECT_NEAR(e.model.B[0], 0.01, 3.0 * e.std_dev.B[0]);
  EXPECT_NEAR(e.model.C[1], 0.5, 3.0 * e.std_dev.C[1]);
  EXPECT_LT(r.output_trend.slope_per_sample, 0.0);  // the fatigue drift, plus the PRBS response's share
  EXPECT_TRUE(r.validation.tests.whiteness.passed);
  EXPECT_TRUE(r.validation.tests.input_correlation.passed);
  EXPECT_GT(r.validation.prediction_fit_percent, r.validation.fit_percent - 1.0);
}

TEST(Identify, OrderComparisonPrefersTheTrueFirstOrder) {
  IdentifyOptions o;
  o.structure = ModelStructure::armax;
  o.orders = ModelOrders{1, 0, 1, 0, 0, 0};
  o.auto_delay = true;
  o.detrend = Detrend::linear;
  const OrderIdentification r =
      identify_orders(cadence_test(6), o, order_grid(ModelStructure::armax, o.orders, 3, 1));
  EXPECT_EQ(r.nk, 3);
  EXPECT_DOUBLE_EQ(r.validation_fraction, 0.3);
  ASSERT_EQ(r.comparison.ranked.size(), 6u);
  EXPECT_EQ(r.comparison.ranked[0].orders.na, 1);
  EXPECT_EQ(r.comparison.ranked[0].orders.nb, 0);
  EXPECT_EQ(r.comparison.ranked[0].orders.nk, 3);
}

TEST(Identify, OptionErrorsNameTheField) {
  IdentifyOptions o;
  o.validation_fraction = 1.5;
  EXPECT_THROW(identify(cadence_test(1), o), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ident
