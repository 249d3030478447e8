#include "fesctl/design/rise_time_polynomial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace fesctl::design {
namespace {

TEST(RiseTimePolynomial, FirstOrderIsThesis255) {
  // hand: (2.55) with Ts = 0.05, t_r = 1: 1 - e^-0.05 q^-1 = 1 - 0.951229424500714 q^-1
  const poly::Polynomial p = rise_time_polynomial(1.0, 0.05, 1);
  ASSERT_EQ(p.degree(), 1);
  EXPECT_DOUBLE_EQ(p[0], 1.0);
  EXPECT_NEAR(p[1], -0.951229424500714, 1e-15);
}

TEST(RiseTimePolynomial, SecondOrderIsThesis256) {
  // hand: (2.56) with Ts = 0.05, t_r = 1: w0 = 3.2, e^-0.16 = 0.852143788966211
  const poly::Polynomial p = rise_time_polynomial(1.0, 0.05, 2);
  ASSERT_EQ(p.degree(), 2);
  EXPECT_NEAR(p[1], -2.0 * 0.852143788966211, 1e-14);
  EXPECT_NEAR(p[2], 0.852143788966211 * 0.852143788966211, 1e-14);
  // Double root at e^{-w0 Ts}: critically damped.
  for (const poly::Complex& z : p.roots()) EXPECT_NEAR(std::abs(z), 0.852143788966211, 1e-6);
}

TEST(RiseTimePolynomial, SecondOrderRiseTimeIsRoughlyTheSpecification) {
  // A critically damped 2nd-order system has a 10-90 % rise time 3.36/w0; (2.56) uses
  // w0 = 3.2/t_r, so the realised rise time is 1.05 t_r (hand: 3.357/3.2).
  const double Ts = 0.01, tr = 2.0;
  const poly::Polynomial p = rise_time_polynomial(tr, Ts, 2);
  std::vector<double> y(2000);
  double y1 = 0.0, y2 = 0.0;
  const double g = p.sum();
  double t10 = -1, t90 = -1;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double v = g * 1.0 - p[1] * y1 - p[2] * y2;
    y2 = y1;
    y1 = v;
    if (t10 < 0 && v >= 0.1) t10 = static_cast<double>(k) * Ts;
    if (t90 < 0 && v >= 0.9) t90 = static_cast<double>(k) * Ts;
  }
  EXPECT_NEAR(t90 - t10, 1.049 * tr, 0.02);
}

TEST(RiseTimePolynomial, ZeroRiseTimeIsDeadBeat) {
  EXPECT_EQ(rise_time_polynomial(0.0, 0.05, 2).degree(), 0);
}

TEST(RiseTimePolynomial, RejectsBadInputNamingTheValue) {
  EXPECT_THROW(rise_time_polynomial(-1.0, 0.05, 2), std::invalid_argument);
  EXPECT_THROW(rise_time_polynomial(1.0, 0.0, 2), std::invalid_argument);
  try {
    rise_time_polynomial(1.0, 0.05, 3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("order = 3"), std::string::npos);
  }
}

}  // namespace
}  // namespace fesctl::design
