#include "fesctl/poly/laurent.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fesctl::poly {
namespace {

TEST(Laurent, ParaProductGolden) {
  // numpy.convolve([2,-1.2,0.32], [0.32,-1.2,2]) = [0.64, -2.784, 5.5424, -2.784, 0.64]
  const LaurentPolynomial phi = LaurentPolynomial::para_product(Polynomial{2.0, -1.2, 0.32});
  EXPECT_EQ(phi.lowest_power(), -2);
  EXPECT_EQ(phi.highest_power(), 2);
  EXPECT_NEAR(phi[0], 5.5424, 1e-14);
  EXPECT_NEAR(phi[1], -2.784, 1e-14);
  EXPECT_NEAR(phi[-1], -2.784, 1e-14);
  EXPECT_NEAR(phi[2], 0.64, 1e-15);
  EXPECT_EQ(phi[3], 0.0);
  EXPECT_TRUE(phi.is_symmetric());
}

TEST(Laurent, AtFrequencyIsSquaredMagnitude) {
  const Polynomial p{1.0, -0.7, 0.1};
  const LaurentPolynomial phi = LaurentPolynomial::para_product(p);
  for (double w : {0.0, 3.0, 17.0, 60.0}) {
    const Complex v = phi.at_frequency(w, 0.05);
    EXPECT_NEAR(v.real(), std::norm(p.at_frequency(w, 0.05)), 1e-14);
    EXPECT_NEAR(v.imag(), 0.0, 1e-14);
  }
}

TEST(Laurent, ProductAndSum) {
  // (q + 1)(1 + q^-1) = q + 2 + q^-1 (hand).
  const LaurentPolynomial a(-1, {1.0, 1.0});
  const LaurentPolynomial b(0, {1.0, 1.0});
  const LaurentPolynomial c = a * b;
  EXPECT_EQ(c.lowest_power(), -1);
  EXPECT_EQ(c.coeffs(), (std::vector<double>{1.0, 2.0, 1.0}));
  EXPECT_TRUE(c.is_symmetric());
  const LaurentPolynomial s = c + LaurentPolynomial(2, {5.0}) * 2.0;
  EXPECT_EQ(s.lowest_power(), -1);
  EXPECT_EQ(s.highest_power(), 2);
  EXPECT_EQ(s[2], 10.0);
  EXPECT_EQ(s[1], 1.0);
  EXPECT_FALSE(s.is_symmetric());
}

TEST(Laurent, FromCausalAndShift) {
  const LaurentPolynomial l = LaurentPolynomial::from_causal(Polynomial{1.0, 2.0});
  EXPECT_EQ(l.lowest_power(), 0);
  EXPECT_EQ(l[1], 2.0);
  const LaurentPolynomial m(-2, {1.0, 2.0, 3.0});
  EXPECT_EQ(m.shifted_to_causal().coefficient_vector(), (std::vector<double>{1.0, 2.0, 3.0}));
}

TEST(Laurent, RejectsBadInput) {
  EXPECT_THROW(LaurentPolynomial(0, {}), std::invalid_argument);
  EXPECT_THROW(LaurentPolynomial(0, {1.0, std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::poly
