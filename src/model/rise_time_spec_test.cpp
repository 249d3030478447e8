#include "fesctl/model/rise_time_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fesctl/model/step_info.hpp"

namespace fesctl::model {
namespace {

// Hand: (2.55) with t_r = 2 s, Ts = 0.05 s: e^{-0.025} = 0.9753099120283326.
TEST(RiseTimeSpec, FirstOrderHand) {
  const Polynomial p = first_order_from_rise_time(2.0, 0.05);
  ASSERT_EQ(p.size(), 2);
  EXPECT_EQ(p[0], 1.0);
  EXPECT_NEAR(p[1], -0.9753099120283326, 1e-16);
}

// Hand: (2.56) with t_r = 2 s: w0 = 1.6 rad/s, e^{-0.08} = 0.9231163463866358,
// e^{-0.16} = 0.8521437889662113.
TEST(RiseTimeSpec, SecondOrderHand) {
  const Polynomial p = second_order_from_rise_time(2.0, 0.05);
  ASSERT_EQ(p.size(), 3);
  EXPECT_NEAR(p[1], -2.0 * 0.9231163463866358, 1e-15);
  EXPECT_NEAR(p[2], 0.8521437889662113, 1e-15);
  // Double root e^{-w0 Ts}: critically damped.
  EXPECT_NEAR(p[1] * p[1] - 4.0 * p[2], 0.0, 1e-14);
}

// The step response of A(1)/A for A from (2.55): t_r is the time constant (63.2 %), the
// 10-90 % rise time is ln 9 t_r. Golden: scipy lfilter -> 4.394401763 s (ln 9 * 2 = 4.3944).
TEST(RiseTimeSpec, FirstOrderStepResponse) {
  const Polynomial A = first_order_from_rise_time(2.0, 0.05);
  const TransferFunction g(Polynomial{A.sum()}, A, 0, 0.05);
  const StepInfo s = step_info(g);
  EXPECT_NEAR(s.rise_time_s, 4.394401763135555, 1e-9);
  EXPECT_NEAR(s.rise_time_s, std::log(9.0) * 2.0, 1e-3);
  // 63.2 % is reached one time constant after the (one-sample-advanced) start:
  // y(k) = 1 - p^{k+1} reaches 1 - e^-1 at (k+1) Ts = t_r.
  const std::vector<double> y = g.step_response(100);
  EXPECT_LT(y[38], 1.0 - std::exp(-1.0));
  EXPECT_GE(y[39], 1.0 - std::exp(-1.0) - 1e-12);
}

// (2.56): 10-90 % rise of the critically damped pair is 3.35791/w0 = 1.049 t_r (continuous,
// scipy brentq on 1-(1+x)e^-x); the discrete polynomial gives 2.098277748 s for t_r = 2 s
// (scipy lfilter golden), within one sample of both t_r and 1.049 t_r.
TEST(RiseTimeSpec, SecondOrderStepResponse) {
  const Polynomial A = second_order_from_rise_time(2.0, 0.05);
  const TransferFunction g(Polynomial{A.sum()}, A, 0, 0.05);
  const StepInfo s = step_info(g);
  EXPECT_NEAR(s.rise_time_s, 2.098277748140252, 1e-9);
  EXPECT_NEAR(s.rise_time_s, 3.3579085614780224 / 1.6, 0.05);
  EXPECT_EQ(s.overshoot_pct, 0.0);
}

TEST(RiseTimeSpec, RejectsBadInput) {
  EXPECT_THROW(first_order_from_rise_time(0.0, 0.05), std::invalid_argument);
  EXPECT_THROW(first_order_from_rise_time(1.0, -0.05), std::invalid_argument);
  EXPECT_THROW(second_order_from_rise_time(std::nan(""), 0.05), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::model
