#include "fesctl/design/weighting_factors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fesctl::design {
namespace {

TEST(WeightingFactors, NamedFactorsAreTable22) {
  const double Ts = 0.05;
  EXPECT_TRUE(poly::approx_equal(WeightingFactor::integrator().polynomial(Ts), poly::Polynomial{1, -1}, 0));
  EXPECT_TRUE(poly::approx_equal(WeightingFactor::nyquist().polynomial(Ts), poly::Polynomial{1, 1}, 0));
  // hand: 2 cos(5.24 * 0.05) = 2 cos(0.262) = 1.93175...
  const poly::Polynomial s = WeightingFactor::sinusoid(5.24).polynomial(Ts);
  EXPECT_NEAR(s[1], -2.0 * std::cos(0.262), 1e-15);
  EXPECT_EQ(s[2], 1.0);
  const poly::Polynomial n = WeightingFactor::period(4).polynomial(Ts);
  EXPECT_TRUE(poly::approx_equal(n, poly::Polynomial{1, 0, 0, 0, -1}, 0));
}

TEST(WeightingFactors, SinusoidFactorAbsorbsItsSinusoid) {
  // (2.28): S̄_d d = 0 for d(k) = a sin(w k Ts + b).
  const double Ts = 0.05, w = 5.24;
  const poly::Polynomial s = WeightingFactor::sinusoid(w).polynomial(Ts);
  for (int k = 2; k < 50; ++k) {
    auto d = [&](int i) { return 1.7 * std::sin(w * Ts * i + 0.3); };
    EXPECT_NEAR(s[0] * d(k) + s[1] * d(k - 1) + s[2] * d(k - 2), 0.0, 1e-12);
  }
  EXPECT_NEAR(std::abs(s.at_frequency(w, Ts)), 0.0, 1e-12);
}

TEST(WeightingFactors, ProductAndValidation) {
  const double Ts = 0.02;
  const poly::Polynomial p = product({WeightingFactor::integrator(), WeightingFactor::nyquist()}, Ts);
  EXPECT_TRUE(poly::approx_equal(p, poly::Polynomial{1, 0, -1}, 1e-15));
  EXPECT_THROW(WeightingFactor::sinusoid(std::numbers::pi / Ts + 1).validate(Ts), std::invalid_argument);
  EXPECT_THROW(WeightingFactor::period(0).validate(Ts), std::invalid_argument);
  EXPECT_THROW(WeightingFactor::given({0.0, 1.0}).validate(Ts), std::invalid_argument);
  EXPECT_THROW(WeightingFactor::given({}).validate(Ts), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::design
