// Roots of badly scaled and ill-conditioned polynomials. Golden values are by hand (Vieta:
// the product and sum of the roots of a quadratic), and the property test checks the
// backward error of thousands of random cases against a rounding-level bound.
#include "fesctl/poly/roots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace fesctl::poly {
namespace {

double rel(double x, double ref) { return std::abs(x - ref) / std::abs(ref); }

// 1e-160 z^2 + z - 1: roots 1 - 1e-160 (= 1 in double) and -1e160 - 1 (= -1e160); by hand
// from a z^2 + z - 1 = 0 with a -> 0. Without the power-of-two scaling c_1/c_0 = 1e160 and
// the discriminant (1e160)^2 overflows, giving -inf and 0.
TEST(Roots, ScalingRecoversRootsOfACoefficientRangeOf1e160) {
  const std::vector<Complex> r = polynomial_roots_descending({1e-160, 1.0, -1.0});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_LT(rel(r[0].real(), -1e160), 1e-15);
  EXPECT_LT(rel(r[1].real(), 1.0), 1e-15);
  EXPECT_EQ(r[0].imag(), 0.0);
}

// z^2 + 1e300 z + 1: roots -1e300 and -1e-300 (product 1, sum -1e300). h^2 would overflow.
TEST(Roots, QuadraticDiscriminantDoesNotOverflow) {
  const std::vector<Complex> r = polynomial_roots_descending({1.0, 1e300, 1.0});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_LT(rel(r[0].real(), -1e300), 1e-15);
  EXPECT_LT(rel(r[1].real(), -1e-300), 1e-15);
}

// z^2 + 1e8 z + 1: the small root is -1/(1e8 - 1e-8 ...) = -1e-8 (1 + 1e-16) (Vieta). The naive
// (-b + sqrt(b^2 - 4))/2 cancels to about 7.45e-9: a relative error of 25 %.
TEST(Roots, QuadraticFormulaIsCancellationFree) {
  const std::vector<Complex> r = polynomial_roots_descending({1.0, 1e8, 1.0});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_LT(rel(r[1].real(), -1e-8), 4e-16);
  EXPECT_LT(rel(r[0].real(), -1e8), 4e-16);
}

// Finite roots of coefficients whose ratio c_m / c_0 is beyond the double range: without the
// power-of-two scaling c_i / c_0 overflows. 1e-200 z^2 + 1e200: z = +-1e200 j; 1e-200 z^3 +
// 1e200: z^3 = -1e400, the real root -10^(400/3) (hand).
TEST(Roots, ScalingKeepsFiniteRootsOfAnOverflowingCoefficientRatio) {
  const std::vector<Complex> r = polynomial_roots_descending({1e-200, 0.0, 1e200});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_LT(rel(r[0].imag(), 1e200), 1e-15);
  EXPECT_LT(std::abs(r[0].real()), 1e185);
  const std::vector<Complex> c = polynomial_roots_descending({1e-200, 0.0, 0.0, 1e200});
  ASSERT_EQ(c.size(), 3u);
  const double real_root = -std::pow(10.0, 400.0 / 3.0);
  int real_roots = 0;
  for (const Complex& z : c) {
    EXPECT_LT(rel(std::abs(z), -real_root), 1e-13);  // 10^(400/3) itself: ~3e-14
    if (std::abs(z.imag()) < 1e-10 * std::abs(z)) {
      ++real_roots;
      EXPECT_LT(rel(z.real(), real_root), 1e-13);
    }
  }
  EXPECT_EQ(real_roots, 1);
}

// A root beyond the double range is reported, not returned as inf: 1e-300 z + 1e300 = 0 at
// z = -1e600; 1e-300 z^2 + 1e300 z + 1e300 has the roots -1e600 and -1 (hand, Vieta).
TEST(Roots, NonFiniteRootIsReported) {
  EXPECT_THROW(polynomial_roots_descending({1e-300, 1e300}), std::range_error);
  EXPECT_THROW(polynomial_roots_descending({1e-300, 1e300, 1e300}), std::range_error);
}

// Roots spread over ten decades: 1e-5, 1e-3, 0.1, 10, 1e3, 1e5 (hand: from the roots), all
// to full relative accuracy (balancing; the property test below is what needs the polish).
TEST(Roots, FullRelativeAccuracyOverTenDecades) {
  const std::vector<double> roots{1e5, 1e3, 10.0, 0.1, 1e-3, 1e-5};
  std::vector<double> c{1.0};
  for (double z : roots) {  // multiply by (z - root), highest power first
    std::vector<double> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= z * c[i];
    }
    c = next;
  }
  const std::vector<Complex> r = polynomial_roots_descending(c);
  ASSERT_EQ(r.size(), roots.size());
  for (std::size_t i = 0; i < roots.size(); ++i) EXPECT_LT(rel(r[i].real(), roots[i]), 1e-14) << roots[i];
}

// Property: 4000 random polynomials from known roots, half well conditioned (|z| in
// [0.2, 2]), half ill conditioned (|z| log-uniform over 1e-6..1e6, leading coefficient
// log-uniform over 1e-150..1e150). Every result is finite, has the right count and a
// backward error at rounding level; well-conditioned roots are forward accurate.
TEST(Roots, RandomWellAndIllConditionedProperty) {
  std::mt19937 gen(20261217);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int trial = 0; trial < 4000; ++trial) {
    const bool ill = trial % 2 == 1;
    const int n = 1 + trial % 9;
    std::vector<Complex> z;
    while (static_cast<int>(z.size()) < n) {
      const double mag = ill ? std::pow(10.0, -6.0 + 12.0 * uni(gen)) : 0.2 + 1.8 * uni(gen);
      if (static_cast<int>(z.size()) + 2 <= n && uni(gen) < 0.5) {
        const Complex w = std::polar(mag, 0.2 + 2.7 * uni(gen));
        z.push_back(w);
        z.push_back(std::conj(w));
      } else {
        z.emplace_back(uni(gen) < 0.5 ? -mag : mag, 0.0);
      }
    }
    const double lead = ill ? std::pow(10.0, -150.0 + 300.0 * uni(gen)) : 1.0;
    std::vector<Complex> cc{lead};
    for (const Complex& w : z) {
      std::vector<Complex> next(cc.size() + 1, 0.0);
      for (std::size_t i = 0; i < cc.size(); ++i) {
        next[i] += cc[i];
        next[i + 1] -= w * cc[i];
      }
      cc = next;
    }
    std::vector<double> c(cc.size());
    for (std::size_t i = 0; i < cc.size(); ++i) c[i] = cc[i].real();
    const std::vector<Complex> r = polynomial_roots_descending(c);
    ASSERT_EQ(static_cast<int>(r.size()), n) << "trial " << trial;
    for (const Complex& w : r) ASSERT_TRUE(std::isfinite(w.real()) && std::isfinite(w.imag())) << "trial " << trial;
    EXPECT_LT(roots_backward_error(c, r), 1e-13) << "trial " << trial;
    if (!ill) {
      double sep = 1e300;
      for (std::size_t i = 0; i < z.size(); ++i)
        for (std::size_t j = i + 1; j < z.size(); ++j) sep = std::min(sep, std::abs(z[i] - z[j]));
      if (sep < 1e-2) continue;  // near-multiple roots: only the backward error is promised
      for (const Complex& w : z) {
        double best = 1e300;
        for (const Complex& x : r) best = std::min(best, std::abs(x - w));
        EXPECT_LT(best / std::abs(w), 1e-8) << "trial " << trial;
      }
    }
  }
}

}  // namespace
}  // namespace fesctl::poly
