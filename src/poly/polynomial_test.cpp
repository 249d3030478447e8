#include "fesctl/poly/polynomial.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "fesctl/poly/roots.hpp"

namespace fesctl::poly {
namespace {

using ::testing::HasSubstr;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Polynomial, DefaultIsZero) {
  const Polynomial p;
  EXPECT_TRUE(p.is_zero());
  EXPECT_EQ(p.degree(), -1);
  EXPECT_EQ(p.size(), 1);
  EXPECT_EQ(p.delay_order(), 0);
  EXPECT_TRUE(p.roots().empty());
}

TEST(Polynomial, RejectsEmptyAndNonFinite) {
  EXPECT_THROW(Polynomial(std::vector<double>{}), std::invalid_argument);
  EXPECT_THAT(message_of([] { Polynomial({1.0, std::nan("")}); }), HasSubstr("p_1"));
  EXPECT_THAT(message_of([] { Polynomial({1.0, 2.0, std::numeric_limits<double>::infinity()}); }),
              HasSubstr("p_2"));
}

TEST(Polynomial, ParseAcceptsSeedNotations) {
  EXPECT_EQ(Polynomial::parse("1 -0.985").coefficient_vector(), (std::vector<double>{1.0, -0.985}));
  EXPECT_EQ(Polynomial::parse("1, -0.985").coefficient_vector(), (std::vector<double>{1.0, -0.985}));
  EXPECT_EQ(Polynomial::parse("[1 -0.985]").coefficient_vector(), (std::vector<double>{1.0, -0.985}));
  EXPECT_EQ(Polynomial::parse(" 0.0035 ").coefficient_vector(), (std::vector<double>{0.0035}));
  EXPECT_EQ(Polynomial::parse("1e-3 2E2").coefficient_vector(), (std::vector<double>{1e-3, 200.0}));
}

TEST(Polynomial, ParseNamesBadToken) {
  EXPECT_THAT(message_of([] { Polynomial::parse("1 -0.9x"); }), HasSubstr("\"-0.9x\""));
  EXPECT_THAT(message_of([] { Polynomial::parse("1 nan"); }), HasSubstr("\"nan\""));
  EXPECT_THAT(message_of([] { Polynomial::parse("  "); }), HasSubstr("no coefficients"));
  EXPECT_THAT(message_of([] { Polynomial::parse("[]"); }), HasSubstr("no coefficients"));
}

TEST(Polynomial, ParseRefusesWhatItWouldOtherwiseReinterpret) {
  // "1,,2" is not [1, 2], "0x1p5" is not 32, and a list too long to be typed is refused.
  EXPECT_THAT(message_of([] { Polynomial::parse("1,,2"); }), HasSubstr("empty coefficient"));
  EXPECT_THAT(message_of([] { Polynomial::parse("1, 2,"); }), HasSubstr("empty coefficient"));
  EXPECT_THAT(message_of([] { Polynomial::parse(",1"); }), HasSubstr("empty coefficient"));
  EXPECT_THAT(message_of([] { Polynomial::parse("1 0x1p5"); }), HasSubstr("\"0x1p5\""));
  std::string many;
  for (std::size_t i = 0; i <= Polynomial::kMaxParsedCoefficients; ++i) many += "1 ";
  EXPECT_THAT(message_of([&many] { Polynomial::parse(many); }), HasSubstr("at most 200"));
  EXPECT_EQ(Polynomial::parse("[1; -0.5]").coefficient_vector(), (std::vector<double>{1.0, -0.5}));
}

TEST(Polynomial, DegreeTrimsExactTrailingZeros) {
  const Polynomial p{1.0, 2.0, 0.0, 0.0};
  EXPECT_EQ(p.size(), 4);
  EXPECT_EQ(p.degree(), 1);
  EXPECT_EQ(p.trimmed().size(), 2);
  const Polynomial q{1.0, 2.0, 1e-17};
  EXPECT_EQ(q.degree(), 2);
  EXPECT_EQ(q.trimmed(1e-15).degree(), 1);
  EXPECT_EQ(Polynomial({0.0, 0.0}).trimmed().size(), 1);
}

TEST(Polynomial, IndexBeyondStoredIsZero) {
  const Polynomial p{1.0, 2.0};
  EXPECT_EQ(p[1], 2.0);
  EXPECT_EQ(p[5], 0.0);
  EXPECT_THROW((void)p[-1], std::out_of_range);
}

TEST(Polynomial, DelayAndShift) {
  EXPECT_EQ(Polynomial::delay(3).coefficient_vector(), (std::vector<double>{0, 0, 0, 1}));
  EXPECT_THROW(Polynomial::delay(-1), std::invalid_argument);
  const Polynomial b{0.0, 0.0, 0.0, 0.0035};
  EXPECT_EQ(b.delay_order(), 3);
  EXPECT_EQ(b.degree(), 3);
  EXPECT_EQ(b.shifted(-3).coefficient_vector(), (std::vector<double>{0.0035}));
  EXPECT_EQ(Polynomial({1.0, 2.0}).shifted(2).coefficient_vector(), (std::vector<double>{0, 0, 1, 2}));
  EXPECT_THAT(message_of([] { Polynomial({0.0, 1.0}).shifted(-2); }), HasSubstr("p_1"));
}

TEST(Polynomial, MonicAndReciprocal) {
  EXPECT_EQ(Polynomial({2.0, -1.0}).monic().coefficient_vector(), (std::vector<double>{1.0, -0.5}));
  EXPECT_THROW(Polynomial({0.0, 1.0}).monic(), std::invalid_argument);
  // q^-n P(q) for P = 1 + 2 q^-1 + 3 q^-2 is 3 + 2 q^-1 + q^-2 (hand).
  EXPECT_EQ(Polynomial({1.0, 2.0, 3.0, 0.0}).reciprocal().coefficient_vector(),
            (std::vector<double>{3.0, 2.0, 1.0}));
}

TEST(Polynomial, EvaluateAndFrequency) {
  const Polynomial p{1.0, -0.5, 0.25};
  EXPECT_DOUBLE_EQ(p.evaluate(2.0), 1.0 - 1.0 + 1.0);
  EXPECT_DOUBLE_EQ(p.sum(), 0.75);
  // Hand: at omega Ts = pi/2, q^-1 = e^{-j pi/2} = -j: 1 + 0.5 j - 0.25.
  const Complex v = p.at_frequency(std::numbers::pi / 2 / 0.05, 0.05);
  EXPECT_NEAR(v.real(), 0.75, 1e-15);
  EXPECT_NEAR(v.imag(), 0.5, 1e-15);
}

TEST(Polynomial, Arithmetic) {
  // numpy.convolve([1,-0.5,0.25],[2,1]) = [2, 0, 0, 0.25]
  const Polynomial prod = Polynomial{1.0, -0.5, 0.25} * Polynomial{2.0, 1.0};
  EXPECT_TRUE(approx_equal(prod, Polynomial{2.0, 0.0, 0.0, 0.25}, 1e-15));
  EXPECT_TRUE(approx_equal(Polynomial{1.0} + Polynomial{0.0, 2.0}, Polynomial{1.0, 2.0}, 0.0));
  EXPECT_TRUE(approx_equal(Polynomial{1.0} - Polynomial{0.0, 2.0}, Polynomial{1.0, -2.0}, 0.0));
  EXPECT_TRUE(approx_equal(-Polynomial{1.0, -2.0}, Polynomial{-1.0, 2.0}, 0.0));
  EXPECT_TRUE(approx_equal(2.0 * Polynomial{1.0, -2.0}, Polynomial{2.0, -4.0}, 0.0));
  EXPECT_TRUE(approx_equal(Polynomial{1.0, -2.0} * 2.0, Polynomial{2.0, -4.0}, 0.0));
  EXPECT_FALSE(approx_equal(Polynomial{1.0}, Polynomial{1.0, 1e-3}, 1e-4));
}

TEST(Polynomial, Divide) {
  // numpy.polydiv: (1 - q^-3)/(1 - q^-1) = 1 + q^-1 + q^-2, remainder 0.
  const DivisionResult d = divide(Polynomial{1.0, 0.0, 0.0, -1.0}, Polynomial{1.0, -1.0});
  EXPECT_TRUE(approx_equal(d.quotient, Polynomial{1.0, 1.0, 1.0}, 1e-15));
  EXPECT_TRUE(d.remainder.is_zero());
  // Hand: (1 + 2x + 3x^2) / (1 + x) = 3x - 1 remainder 2.
  const DivisionResult e = divide(Polynomial{1.0, 2.0, 3.0}, Polynomial{1.0, 1.0});
  EXPECT_TRUE(approx_equal(e.quotient, Polynomial{-1.0, 3.0}, 1e-15));
  EXPECT_TRUE(approx_equal(e.remainder, Polynomial{2.0}, 1e-15));
  EXPECT_THROW(divide(Polynomial{1.0}, Polynomial{}), std::invalid_argument);
}

TEST(Polynomial, DivideProperty) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> a(12), b(5);
    for (double& v : a) v = u(gen);
    for (double& v : b) v = u(gen);
    b.back() = 1.0 + std::abs(b.back());  // keep the quotient well conditioned
    const Polynomial A(a), B(b);
    const DivisionResult d = divide(A, B);
    EXPECT_LT(d.remainder.degree(), B.degree());
    EXPECT_TRUE(approx_equal(d.quotient * B + d.remainder, A, 1e-9));
  }
}

TEST(Polynomial, RootsGolden) {
  // numpy.roots([1,-1.5,0.7]) = 0.75 +- 0.37080992435478327j
  const std::vector<Complex> r = Polynomial{1.0, -1.5, 0.7}.roots();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0].real(), 0.75, 1e-15);
  EXPECT_NEAR(r[0].imag(), 0.37080992435478327, 1e-15);
  EXPECT_EQ(r[1], std::conj(r[0]));
  // A delay is not a root: q^-3 0.0035 has no finite zeros (M1 of the cycling paper).
  EXPECT_TRUE(Polynomial({0.0, 0.0, 0.0, 0.0035}).roots().empty());
  // 1 - 0.985 q^-1: pole at 0.985.
  const std::vector<Complex> p = Polynomial{1.0, -0.985}.roots();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], Complex(0.985, 0.0));
  // Delay removed before rooting: q^-2 (1 - 0.5 q^-1) has the single zero 0.5.
  const std::vector<Complex> d = Polynomial{0.0, 0.0, 1.0, -0.5}.roots();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].real(), 0.5, 1e-15);
}

TEST(Polynomial, FromRootsGolden) {
  // Hand: (1 - 0.5 q^-1)(1 + 0.25 q^-1) = 1 - 0.25 q^-1 - 0.125 q^-2.
  EXPECT_TRUE(approx_equal(Polynomial::from_roots({{0.5, 0.0}, {-0.25, 0.0}}), Polynomial{1.0, -0.25, -0.125}, 1e-16));
  // Hand: poles 0.75 +- 0.5j: 1 - 1.5 q^-1 + 0.8125 q^-2, times gain 2.
  EXPECT_TRUE(approx_equal(Polynomial::from_roots({{0.75, 0.5}, {0.75, -0.5}}, 2.0), Polynomial{2.0, -3.0, 1.625},
                           1e-15));
  EXPECT_THROW(Polynomial::from_roots({{0.75, 0.5}}), std::invalid_argument);
  EXPECT_TRUE(approx_equal(Polynomial::from_roots({}), Polynomial{1.0}, 0.0));
}

// Random real polynomials with a few complex pairs: from_roots(roots(p)) == p.
TEST(Polynomial, RootsRoundTripProperty) {
  std::mt19937 gen(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 12;
    std::vector<double> c(static_cast<std::size_t>(n) + 1);
    c[0] = 1.0;
    for (int i = 1; i <= n; ++i) c[static_cast<std::size_t>(i)] = u(gen);
    const Polynomial p(c);
    const std::vector<Complex> r = p.roots();
    ASSERT_EQ(static_cast<int>(r.size()), n);
    EXPECT_TRUE(approx_equal(Polynomial::from_roots(r), p, 1e-11)) << p.to_string();
  }
}

// Repetitive control: 1 - q^-75 has the 75 roots of unity exp(2 pi j k / 75) (hand).
TEST(Polynomial, RootsOfRepetitiveDenominator) {
  std::vector<double> c(76, 0.0);
  c[0] = 1.0;
  c[75] = -1.0;
  const std::vector<Complex> r = Polynomial(c).roots();
  ASSERT_EQ(r.size(), 75u);
  for (const Complex& z : r) {
    EXPECT_NEAR(std::abs(z), 1.0, 1e-13);
    const double k = std::arg(z) * 75.0 / (2.0 * std::numbers::pi);
    EXPECT_NEAR(k, std::round(k), 1e-11);
  }
  EXPECT_TRUE(approx_equal(Polynomial::from_roots(r), Polynomial(c), 1e-12));
}

// Degree 80: (1 - q^-75) (1 - 0.9 q^-1)(1 - 1.2 q^-1 + 0.5 q^-2)(1 + 0.3 q^-1)(1 - 0.5 q^-1).
TEST(Polynomial, RootsDegreeEighty) {
  std::vector<double> c(76, 0.0);
  c[0] = 1.0;
  c[75] = -1.0;
  const Polynomial p = Polynomial(c) * Polynomial{1.0, -0.9} * Polynomial{1.0, -1.2, 0.5} * Polynomial{1.0, 0.3} *
                       Polynomial{1.0, -0.5};
  ASSERT_EQ(p.degree(), 80);
  const std::vector<Complex> r = p.roots();
  ASSERT_EQ(r.size(), 80u);
  // z^80 P(z^-1) has the coefficients of P in descending powers of z.
  const std::vector<double> desc = p.coefficient_vector();
  EXPECT_LT(roots_backward_error(desc, r), 1e-14);
  EXPECT_TRUE(approx_equal(Polynomial::from_roots(r), p, 1e-11));
  // The well separated inner roots are accurate: 0.5 and -0.3 (hand).
  auto has = [&](Complex z0) {
    return std::any_of(r.begin(), r.end(), [&](Complex z) { return std::abs(z - z0) < 1e-10; });
  };
  EXPECT_TRUE(has({0.5, 0.0}));
  EXPECT_TRUE(has({-0.3, 0.0}));
  EXPECT_TRUE(has({0.6, std::sqrt(0.5 - 0.36)}));
}

TEST(Polynomial, RootsBadlyScaled) {
  // Roots 1e-4, 1, 1e4 (hand): balancing keeps all three accurate.
  const Polynomial p = Polynomial::from_roots({{1e-4, 0}, {1.0, 0}, {1e4, 0}});
  const std::vector<Complex> r = p.roots();
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0].real() / 1e4, 1.0, 1e-13);
  EXPECT_NEAR(r[1].real(), 1.0, 1e-13);
  EXPECT_NEAR(r[2].real() / 1e-4, 1.0, 1e-12);
}

// A fourfold root: computed roots scatter by ~eps^(1/4) around 0.5, yet they are a
// backward-stable answer and multiply back to the polynomial.
TEST(Polynomial, ClusteredRoots) {
  const Polynomial p = Polynomial::from_roots({{0.5, 0}, {0.5, 0}, {0.5, 0}, {0.5, 0}});
  const std::vector<Complex> r = p.roots();
  ASSERT_EQ(r.size(), 4u);
  for (const Complex& z : r) EXPECT_NEAR(std::abs(z - 0.5), 0.0, 1e-3);
  EXPECT_TRUE(approx_equal(Polynomial::from_roots(r), p, 1e-13));
  EXPECT_LT(roots_backward_error(p.coefficient_vector(), r), 1e-15);
}

TEST(Polynomial, ToString) {
  EXPECT_EQ(Polynomial({1.0, -0.985}).to_string(), "1 - 0.985 q^-1");
  EXPECT_EQ(Polynomial({0.0, 0.0, 0.0, 0.0035}).to_string(), "0.0035 q^-3");
  EXPECT_EQ(Polynomial().to_string(), "0");
  EXPECT_EQ(Polynomial({1.0, 0.0, -1.0}).to_string(), "1 - q^-2");
}

}  // namespace
}  // namespace fesctl::poly
