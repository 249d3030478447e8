#include "fesctl/poly/algebra.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

namespace fesctl::poly {
namespace {

using ::testing::HasSubstr;

Polynomial repetitive(int N) {  // 1 - q^-N, Table 2.2
  std::vector<double> c(static_cast<std::size_t>(N) + 1, 0.0);
  c.front() = 1.0;
  c.back() = -1.0;
  return Polynomial(c);
}

Polynomial random_stable(std::mt19937& gen, int n, double max_radius) {
  std::uniform_real_distribution<double> rad(0.05, max_radius), ang(0.0, std::numbers::pi);
  std::vector<Complex> r;
  while (static_cast<int>(r.size()) + 2 <= n) {
    const Complex z = std::polar(rad(gen), ang(gen));
    r.push_back(z);
    r.push_back(std::conj(z));
  }
  if (static_cast<int>(r.size()) < n) r.emplace_back(rad(gen) * (ang(gen) > 1.5 ? 1.0 : -1.0), 0.0);
  return Polynomial::from_roots(r);
}

double max_abs(const Polynomial& p) {
  double m = 0.0;
  for (double v : p.coeffs()) m = std::max(m, std::abs(v));
  return m;
}

// Hand values: 1 - 1.5 q^-1 + 0.7 q^-2 has |z|^2 = 0.7 (stable); 1 - 2.5 q^-1 + q^-2 has the
// roots 2 and 0.5; 1 + q^-1 has its root on the circle (not strictly inside).
TEST(StrictlyStable, HandValues) {
  EXPECT_TRUE(strictly_stable(Polynomial{1.0, -1.5, 0.7}));
  EXPECT_FALSE(strictly_stable(Polynomial{1.0, -2.5, 1.0}));
  EXPECT_FALSE(strictly_stable(Polynomial{1.0, 1.0}));
  EXPECT_TRUE(strictly_stable(Polynomial{2.0}));             // no roots
  EXPECT_TRUE(strictly_stable(Polynomial{2.0, -1.0, 0.0}));  // root 0.5, trailing zero
  EXPECT_FALSE(strictly_stable(Polynomial{0.5, -1.0}));      // root 2 (not monic)
  EXPECT_THROW(strictly_stable(Polynomial{0.0, 1.0}), std::invalid_argument);
}

// Property: the Schur-Cohn verdict equals the roots' (companion eigenvalues) for random
// polynomials of degree 1-20 whose largest root is not within 1e-6 of the circle, with
// coefficients both from random roots (either side of the circle) and drawn directly.
TEST(StrictlyStable, AgreesWithTheRootsProperty) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::uniform_int_distribution<int> deg(1, 20);
  int stable = 0, unstable = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = deg(gen);
    Polynomial p;
    if (trial % 2 == 0) {
      p = random_stable(gen, n, 1.3) * (1.0 + trial % 3);  // roots up to |z| = 1.3
    } else {
      std::vector<double> c(static_cast<std::size_t>(n) + 1);
      for (double& v : c) v = u(gen) / static_cast<double>(n);
      c[0] = 1.0;
      p = Polynomial(c);
    }
    double radius = 0.0;
    for (const Complex& z : p.roots()) radius = std::max(radius, std::abs(z));
    if (std::abs(radius - 1.0) < 1e-6) continue;
    const bool by_roots = radius < 1.0;
    EXPECT_EQ(strictly_stable(p), by_roots)
        << "trial " << trial << " p = " << p.to_string() << " radius " << radius;
    (by_roots ? stable : unstable) += 1;
  }
  EXPECT_GT(stable, 300);  // both verdicts were exercised
  EXPECT_GT(unstable, 300);
}

TEST(DampingRatio, HandValues) {
  EXPECT_DOUBLE_EQ(damping_ratio({0.5, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(damping_ratio({0.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(damping_ratio({1.0, 0.0}), 0.0);
  // Hand: z = exp(s) with s = -0.5 + 1j (Ts = 1): zeta = 0.5 / sqrt(1.25) = 0.4472135955.
  const Complex z = std::exp(Complex(-0.5, 1.0));
  EXPECT_NEAR(damping_ratio(z), 0.5 / std::sqrt(1.25), 1e-15);
  EXPECT_LT(damping_ratio({1.1, 0.0}), 0.0);
  // Negative real z = -0.5: s = ln 0.5 + j pi; zeta = 0.6931/sqrt(0.6931^2 + pi^2) = 0.2155.
  EXPECT_NEAR(damping_ratio({-0.5, 0.0}), std::log(2.0) / std::hypot(std::log(2.0), std::numbers::pi), 1e-15);
}

TEST(Factorization, WellDampedSplitsAsThesis223) {
  // A = 2 (1 - 0.5 q^-1)(1 - 0.9 q^-1 e^{+-j 1.2}) (lightly damped pair) q^-1.
  const Complex z = std::polar(0.9, 1.2);
  const Polynomial well{1.0, -0.5};
  const Polynomial light = Polynomial::from_roots({z, std::conj(z)});
  const Polynomial p = (well * light * 2.0).shifted(1);
  // zeta of the pair: -ln 0.9 / hypot(ln 0.9, 1.2) = 0.0875 (hand), below 0.3.
  const Factorization f = factor_well_damped(p, 0.95, 0.3);
  EXPECT_TRUE(approx_equal(f.cancellable, well, 1e-14));
  EXPECT_TRUE(approx_equal(f.rest, (light * 2.0).shifted(1), 1e-14));
  EXPECT_TRUE(approx_equal(f.cancellable * f.rest, p, 1e-14));
  // With a low damping threshold both factors are cancellable; radius still applies.
  const Factorization g = factor_well_damped(p, 0.95, 0.05);
  EXPECT_EQ(g.cancellable.degree(), 3);
  EXPECT_TRUE(approx_equal(g.rest, Polynomial{0.0, 2.0}, 1e-14));
  EXPECT_EQ(factor_well_damped(p, 0.8, 0.0).cancellable.degree(), 1);
  EXPECT_THROW(factor_well_damped(p, -1.0, 0.3), std::invalid_argument);
  EXPECT_THROW(factor_well_damped(p, 0.9, 2.0), std::invalid_argument);
  EXPECT_THROW(factor_well_damped(Polynomial(), 0.9, 0.3), std::invalid_argument);
}

TEST(Factorization, Stable) {
  // B = 0.5 q^-2 (1 + 1.5 q^-1)(1 - 0.3 q^-1): the zero -1.5 is unstable (hand).
  const Polynomial p = (Polynomial{1.0, 1.5} * Polynomial{1.0, -0.3} * 0.5).shifted(2);
  const Factorization f = factor_stable(p);
  EXPECT_TRUE(approx_equal(f.cancellable, Polynomial{1.0, -0.3}, 1e-14));
  EXPECT_TRUE(approx_equal(f.rest, Polynomial{0.0, 0.0, 0.5, 0.75}, 1e-14));
  EXPECT_EQ(factor_stable(p, 0.8).cancellable.degree(), 0);
  EXPECT_THROW(factor_stable(p, 1.5), std::invalid_argument);
}

// Property: random P = g q^-k prod(...) -> cancellable * rest == P, cancellable monic, and
// every root sits on the side of the threshold its factor says.
TEST(Factorization, RandomProperty) {
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::uniform_int_distribution<int> deg(1, 9), delay(0, 3);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> c(static_cast<std::size_t>(deg(gen)) + 1);
    for (double& v : c) v = u(gen);
    const Polynomial p = Polynomial(c).shifted(delay(gen));
    const Factorization f = factor_well_damped(p, 0.9, 0.4);
    EXPECT_EQ(f.cancellable[0], 1.0);
    EXPECT_TRUE(approx_equal(f.cancellable * f.rest, p, 1e-10 * max_abs(p))) << p.to_string();
    for (const Complex& z : f.cancellable.roots()) {
      EXPECT_LT(std::abs(z), 0.9 + 1e-9);
      EXPECT_GE(damping_ratio(z), 0.4 - 1e-9);
    }
    for (const Complex& z : f.rest.roots()) EXPECT_TRUE(std::abs(z) >= 0.9 - 1e-9 || damping_ratio(z) < 0.4 + 1e-9);
    EXPECT_EQ(f.rest.delay_order(), p.delay_order());
  }
}

TEST(CommonRoot, FindsSharedFactor) {
  const Polynomial a = Polynomial{1.0, -1.0} * Polynomial{1.0, -0.985};
  const Polynomial b = Polynomial{0.0, 0.0, 0.0, 0.0035} * Polynomial{1.0, -0.985};
  const auto r = common_root(a, b);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->real(), 0.985, 1e-12);
  EXPECT_FALSE(coprime(a, b));
  EXPECT_TRUE(coprime(Polynomial{1.0, -0.985}, Polynomial{0.0, 0.0, 0.0, 0.0035}));
  // Both with a delay factor share q^-1 ("root at infinity" of the z-plane view).
  const auto inf = common_root(Polynomial{0.0, 1.0}, Polynomial{0.0, 0.0, 1.0});
  ASSERT_TRUE(inf.has_value());
  EXPECT_TRUE(std::isinf(inf->real()));
  // Nearly common roots: 1e-4 apart is coprime at the default tolerance, 1e-8 is not.
  EXPECT_TRUE(coprime(Polynomial{1.0, -0.5}, Polynomial{1.0, -0.5001}));
  EXPECT_FALSE(coprime(Polynomial{1.0, -0.5}, Polynomial{1.0, -0.50000001}));
  EXPECT_THROW(common_root(Polynomial(), a), std::invalid_argument);
}

// Golden: numpy.linalg.solve of the Sylvester system (2.32) for M1 of the cycling paper with
// integral action: A = (1 - q^-1)(1 - 0.985 q^-1), B = 0.0035 q^-3, A_cl = (1 - 0.8 q^-1)^2.
TEST(Diophantine, GoldenCase239) {
  const Polynomial A = Polynomial{1.0, -1.0} * Polynomial{1.0, -0.985};
  const Polynomial B{0.0, 0.0, 0.0, 0.0035};
  const Polynomial Acl = Polynomial{1.0, -0.8} * Polynomial{1.0, -0.8};
  const DiophantineSolution s = solve_diophantine(A, B, Acl);
  ASSERT_EQ(s.R.size(), 3);  // deg R = deg B - 1 (2.40)
  ASSERT_EQ(s.S.size(), 2);  // deg S = deg A - 1 (2.41)
  EXPECT_NEAR(s.R[0], 1.0, 1e-13);
  EXPECT_NEAR(s.R[1], 0.3849999999999999, 1e-13);
  EXPECT_NEAR(s.R[2], 0.41922499999999985, 1e-13);
  EXPECT_NEAR(s.S[0], 129.4104642857142, 1e-10);
  EXPECT_NEAR(s.S[1], -117.98189285714282, 1e-10);
  EXPECT_LT(s.residual, 1e-14);
  EXPECT_GT(s.condition_estimate, 1.0);
}

// Golden: numpy.linalg.solve for deg A_cl > deg A + deg B - 1: A = 1 - 0.9 q^-1,
// B = 0.5 q^-1, A_cl = (1-0.1q^-1)(1-0.2q^-1)(1-0.3q^-1): deg S = 0 (2.34), deg R = 2 (2.36).
TEST(Diophantine, GoldenCaseHighDegreeAcl) {
  const Polynomial A{1.0, -0.9};
  const Polynomial B{0.0, 0.5};
  const Polynomial Acl = Polynomial::from_roots({{0.1, 0}, {0.2, 0}, {0.3, 0}});
  const DiophantineSolution s = solve_diophantine(A, B, Acl);
  ASSERT_EQ(s.R.size(), 3);
  ASSERT_EQ(s.S.size(), 1);
  EXPECT_NEAR(s.R[0], 1.0, 1e-14);
  EXPECT_NEAR(s.R[1], -0.11481481481481481, 1e-14);
  EXPECT_NEAR(s.R[2], 0.00666666666666665, 1e-14);
  EXPECT_NEAR(s.S[0], 0.8296296296296297, 1e-14);
  EXPECT_LT(s.residual, 1e-15);
}

TEST(Diophantine, ConstantPolynomials) {
  // B constant: deg R = -1 (R = 0), S = A_cl / b0 when deg A_cl < deg A.
  const DiophantineSolution s = solve_diophantine(Polynomial{1.0, -0.5}, Polynomial{2.0}, Polynomial{1.0});
  EXPECT_TRUE(s.R.is_zero());
  EXPECT_TRUE(approx_equal(s.S, Polynomial{0.5}, 1e-15));
  // A constant: S = 0 and R = A_cl / a0.
  const DiophantineSolution t = solve_diophantine(Polynomial{2.0}, Polynomial{0.0, 1.0}, Polynomial{1.0, 0.4});
  EXPECT_TRUE(approx_equal(t.R * 2.0 + Polynomial{0.0, 1.0} * t.S, Polynomial{1.0, 0.4}, 1e-15));
}

TEST(Diophantine, NotCoprimeNamesTheRoot) {
  const Polynomial A = Polynomial{1.0, -1.0} * Polynomial{1.0, -0.985};
  const Polynomial B = Polynomial{0.0, 0.0, 0.0, 0.0035} * Polynomial{1.0, -0.985};
  try {
    solve_diophantine(A, B, Polynomial{1.0, -0.8});
    FAIL() << "expected NotCoprimeError";
  } catch (const NotCoprimeError& e) {
    EXPECT_NEAR(e.shared_root().real(), 0.985, 1e-10);
    EXPECT_THAT(e.what(), HasSubstr("0.985"));
    EXPECT_THAT(e.what(), HasSubstr("(C4)"));
  }
  // A double root shared with B (computed roots perturbed by ~1e-8) is still found.
  const Polynomial A2 = Polynomial{1.0, -0.7} * Polynomial{1.0, -0.7} * Polynomial{1.0, 0.2};
  const Polynomial B2 = Polynomial{0.0, 1.0, -0.7};
  EXPECT_THROW(solve_diophantine(A2, B2, Polynomial{1.0}), NotCoprimeError);
  // Common delay: A(0) = 0 and B(0) = 0.
  EXPECT_THROW(solve_diophantine(Polynomial{0.0, 1.0}, Polynomial{0.0, 1.0, 0.5}, Polynomial{1.0}),
               NotCoprimeError);
  EXPECT_THROW(solve_diophantine(Polynomial(), Polynomial{1.0}, Polynomial{1.0}), std::invalid_argument);
}

// Nearly common roots (1e-4 apart): still solvable, residual at rounding level, but the
// solution is large and the condition estimate reports the trouble.
TEST(Diophantine, NearlyCommonRoots) {
  const Polynomial A = Polynomial{1.0, -0.5} * Polynomial{1.0, -0.2};
  const Polynomial B = Polynomial{0.0, 1.0, -0.5001};
  const Polynomial Acl = Polynomial{1.0, -0.3} * Polynomial{1.0, -0.3};
  const DiophantineSolution s = solve_diophantine(A, B, Acl);
  EXPECT_GT(s.condition_estimate, 1e3);
  EXPECT_LT(s.residual, 1e-12);
  EXPECT_GT(max_abs(s.S), 1e2);
}

// Property: random coprime (A, B, A_cl), both degree cases: residual at rounding level and
// minimal degrees as (2.34)-(2.41).
TEST(Diophantine, RandomProperty) {
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> deg(1, 6), delay(0, 3);
  for (int trial = 0; trial < 300; ++trial) {
    const int na = deg(gen), nb0 = deg(gen) - 1, nk = delay(gen);
    const Polynomial A = random_stable(gen, na, 0.99);
    std::vector<double> b(static_cast<std::size_t>(nb0) + 1);
    for (double& v : b) v = u(gen);
    const Polynomial B = Polynomial(b).shifted(nk);
    const int nb = B.degree();
    const int nc = trial % 2 == 0 ? na + nb - 1 : na + nb + 2;
    const Polynomial Acl = random_stable(gen, std::max(nc, 0), 0.9);
    const DiophantineSolution s = solve_diophantine(A, B, Acl);
    if (nc <= na + nb - 1) {
      EXPECT_EQ(s.R.size(), std::max(nb, 1));  // deg R = nb - 1; R = 0 stored as one zero
      EXPECT_EQ(s.S.size(), na);
      if (nb == 0) {
        EXPECT_TRUE(s.R.is_zero());
      }
    } else {
      EXPECT_EQ(s.R.size(), nc - na + 1);
      EXPECT_EQ(s.S.size(), na);
    }
    const Polynomial e = A * s.R + B * s.S - Acl;
    const double scale = std::max({1.0, max_abs(s.R) * max_abs(A), max_abs(s.S) * max_abs(B)});
    EXPECT_LT(max_abs(e) / scale, 1e-13) << "trial " << trial;
    EXPECT_NEAR(s.residual, max_abs(e), 1e-12 * scale);
  }
}

// Repetitive control (thesis 5.7, N = 75): A = (1 - q^-75)(1 - 0.968 q^-1), B = 0.0039 q^-3
// (1 + 0.5 q^-1), A_cl of degree 80 with random stable roots (|z| < 0.7).
TEST(Diophantine, DegreeEightyRepetitive) {
  const Polynomial A = repetitive(75) * Polynomial{1.0, -0.968};
  const Polynomial B = Polynomial{0.0, 0.0, 0.0, 0.0039, 0.00195};
  std::mt19937 gen(5);
  const Polynomial Acl = random_stable(gen, 80, 0.7);
  const DiophantineSolution s = solve_diophantine(A, B, Acl);
  // deg A_cl = 80 > deg A + deg B - 1 = 79: deg S = 75 (2.34), deg R = 80 - 76 = 4 (2.36).
  EXPECT_EQ(s.R.size(), 5);
  EXPECT_EQ(s.S.size(), 76);
  const double scale = std::max({1.0, max_abs(s.R) * max_abs(A), max_abs(s.S) * max_abs(B)});
  EXPECT_LT(s.residual / scale, 1e-13) << "residual " << s.residual << " scale " << scale;
  // An independent check of the solution on the unit circle: A R + B S == A_cl pointwise.
  for (double w : {0.1, 1.0, 7.0, 31.0}) {
    const Complex lhs = A.at_frequency(w, 0.05) * s.R.at_frequency(w, 0.05) + B.at_frequency(w, 0.05) * s.S.at_frequency(w, 0.05);
    EXPECT_LT(std::abs(lhs - Acl.at_frequency(w, 0.05)), 1e-10 * scale);
  }
}

// Case (2.39) at degree 80 with the noise-rejection factor S_d = 1 + q^-1 in B (thesis
// 6.2); N = 75 is odd, so 1 - q^-75 and 1 + q^-1 are coprime.
TEST(Diophantine, DegreeEightyCase239) {
  const Polynomial A = repetitive(75) * Polynomial{1.0, -0.968} * Polynomial{1.0, -1.0};
  const Polynomial B = Polynomial{0.0, 0.0, 0.0, 0.0039} * Polynomial{1.0, 1.0};
  std::mt19937 gen(8);
  const Polynomial Acl = random_stable(gen, A.degree() + B.degree() - 1, 0.8);
  const DiophantineSolution s = solve_diophantine(A, B, Acl);
  EXPECT_EQ(s.R.size(), B.degree());  // deg R = deg B - 1
  EXPECT_EQ(s.S.size(), A.degree());  // deg S = deg A - 1
  const double scale = std::max({1.0, max_abs(s.R) * max_abs(A), max_abs(s.S) * max_abs(B)});
  EXPECT_LT(s.residual / scale, 1e-14);
  EXPECT_LT(s.condition_estimate, 1e4);
}

// Not coprime at degree 80: 1 - q^-75 and B = q^-3 (1 - q^-1) share z = 1.
TEST(Diophantine, DegreeEightyNotCoprime) {
  const Polynomial A = repetitive(75) * Polynomial{1.0, -0.968};
  const Polynomial B = Polynomial{0.0, 0.0, 0.0, 0.0039} * Polynomial{1.0, -1.0};
  try {
    solve_diophantine(A, B, Polynomial{1.0, -0.5});
    FAIL();
  } catch (const NotCoprimeError& e) {
    EXPECT_NEAR(e.shared_root().real(), 1.0, 1e-9);
    EXPECT_NEAR(e.shared_root().imag(), 0.0, 1e-9);
    EXPECT_THAT(e.what(), HasSubstr("z = 1"));
  }
}

// Roots 1e-7 apart count as shared (tolerance 1e-6); 1e-5 apart are solved, with the
// condition estimate growing like 1/separation.
TEST(Diophantine, NearlyCommonRootsThreshold) {
  const Polynomial A = Polynomial{1.0, -0.9} * Polynomial{1.0, 0.4};
  const Polynomial Acl = Polynomial{1.0, -0.5};
  EXPECT_THROW(solve_diophantine(A, Polynomial{0.0, 1.0, -0.9000001}, Acl), NotCoprimeError);
  const DiophantineSolution s = solve_diophantine(A, Polynomial{0.0, 1.0, -0.90001}, Acl);
  EXPECT_GT(s.condition_estimate, 1e4);
  const double scale = std::max({1.0, max_abs(s.R) * max_abs(A), max_abs(s.S)});
  EXPECT_LT(s.residual / scale, 1e-14);
}

// Golden: D = 2 - 1.2 q^-1 + 0.32 q^-2 (roots 0.3 +- 0.26458j, stable); phi = D D* from
// numpy.convolve; spectral_factorize must return D.
TEST(Spectral, GoldenDegreeTwo) {
  const LaurentPolynomial phi(-2, {0.64, -2.784, 5.5424, -2.784, 0.64});
  const SpectralFactor f = spectral_factorize(phi);
  EXPECT_TRUE(approx_equal(f.D, Polynomial{2.0, -1.2, 0.32}, 1e-14)) << f.D.to_string();
  EXPECT_LT(f.residual, 1e-15);
}

TEST(Spectral, Constant) {
  const SpectralFactor f = spectral_factorize(LaurentPolynomial(0, {4.0}));
  EXPECT_TRUE(approx_equal(f.D, Polynomial{2.0}, 0.0));
  EXPECT_THROW(spectral_factorize(LaurentPolynomial(0, {-4.0})), std::invalid_argument);
}

// LQG density (2.46) with S_d = R_d = 1, rho = 0.1 for M1: B B* + rho A A*; golden from
// scipy: numpy.roots of q^3 phi, the stable roots and the gain from phi(1).
TEST(Spectral, LqgDensityOfM1) {
  const Polynomial A{1.0, -0.985};
  const Polynomial B{0.0, 0.0, 0.0, 0.0035};
  const LaurentPolynomial phi = LaurentPolynomial::para_product(B) + LaurentPolynomial::para_product(A) * 0.1;
  const SpectralFactor f = spectral_factorize(phi);
  EXPECT_LT(f.residual, 1e-14);
  EXPECT_GT(f.D[0], 0.0);
  for (const Complex& z : f.D.roots()) EXPECT_LT(std::abs(z), 1.0);
  // D D* reproduces phi (property) and D(1)^2 = phi(1) (hand: 0.0035^2 + 0.1 * 0.015^2).
  EXPECT_NEAR(f.D.sum() * f.D.sum(), 0.0035 * 0.0035 + 0.1 * 0.015 * 0.015, 1e-16);
}

// A delay in D cancels in D D*: the factor of q^-2 (1 - 0.5 q^-1) is 1 - 0.5 q^-1 (hand).
TEST(Spectral, DelayCancels) {
  const SpectralFactor f = spectral_factorize(LaurentPolynomial::para_product(Polynomial{0.0, 0.0, 1.0, -0.5}));
  EXPECT_TRUE(approx_equal(f.D, Polynomial{1.0, -0.5}, 1e-15)) << f.D.to_string();
  // Stored range wider than the support (zeros at both ends) is accepted.
  const SpectralFactor g = spectral_factorize(LaurentPolynomial(-2, {0.0, -0.5, 1.25, -0.5, 0.0}));
  EXPECT_TRUE(approx_equal(g.D, Polynomial{1.0, -0.5}, 1e-15)) << g.D.to_string();
}

// An unstable root of the generating polynomial is reflected: (1 - 2 q^-1)(1 - 2 q) =
// 4 (1 - 0.5 q^-1)(1 - 0.5 q), so D = 2 - q^-1 (hand).
TEST(Spectral, ReflectsUnstableRoots) {
  const SpectralFactor f = spectral_factorize(LaurentPolynomial::para_product(Polynomial{1.0, -2.0}));
  EXPECT_TRUE(approx_equal(f.D, Polynomial{2.0, -1.0}, 1e-14)) << f.D.to_string();
}

TEST(Spectral, RejectsAsymmetric) {
  try {
    spectral_factorize(LaurentPolynomial(-1, {1.0, 3.0, 2.0}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("not symmetric"));
  }
}

TEST(Spectral, UnitCircleRootsRejected) {
  // (1 - q^-1)(1 - q) = -q + 2 - q^-1 has a double root at z = 1 (condition (C2)).
  try {
    spectral_factorize(LaurentPolynomial(-1, {-1.0, 2.0, -1.0}));
    FAIL() << "expected UnitCircleRootError";
  } catch (const UnitCircleRootError& e) {
    EXPECT_NEAR(std::abs(e.root()), 1.0, 1e-6);
    EXPECT_THAT(e.what(), HasSubstr("unit circle"));
  }
  // A pair on the circle at +-1 rad inside a larger density.
  const Polynomial osc = Polynomial::from_roots({std::polar(1.0, 1.0), std::polar(1.0, -1.0)});
  const LaurentPolynomial phi = LaurentPolynomial::para_product(osc * Polynomial{1.0, -0.5});
  EXPECT_THROW(spectral_factorize(phi), UnitCircleRootError);
}

// Roots close to the circle (radius 0.999) are still factorised accurately.
TEST(Spectral, RootsNearUnitCircle) {
  const Polynomial D = Polynomial::from_roots({std::polar(0.999, 0.3), std::polar(0.999, -0.3), {0.995, 0.0}}) * 1.5;
  const SpectralFactor f = spectral_factorize(LaurentPolynomial::para_product(D));
  EXPECT_TRUE(approx_equal(f.D, D, 1e-9)) << f.D.to_string();
  EXPECT_LT(f.residual, 1e-14);
}

// 1 - q^-75 has all its roots on the circle: B B* = 0 leaves rho A A* without a factor.
TEST(Spectral, RepetitiveDensityWithoutInputWeightRejected) {
  EXPECT_THROW(spectral_factorize(LaurentPolynomial::para_product(repetitive(75)) * 0.1), UnitCircleRootError);
}

// Degree 80 with roots near the circle (radius 0.9995): still factorised, residual tiny.
TEST(Spectral, DegreeEightyNearCircle) {
  std::vector<Complex> r;
  for (int k = 0; k < 40; ++k) {
    const Complex z = std::polar(k % 4 == 0 ? 0.9995 : 0.6, 0.07 + 0.078 * k);
    r.push_back(z);
    r.push_back(std::conj(z));
  }
  const Polynomial D = Polynomial::from_roots(r);
  const SpectralFactor f = spectral_factorize(LaurentPolynomial::para_product(D));
  EXPECT_LT(f.residual, 1e-13);
  EXPECT_EQ(f.D.degree(), 80);
  for (const Complex& z : f.D.roots()) EXPECT_LT(std::abs(z), 1.0);
}

// Property: random stable D of degree 1..12 -> spectral_factorize(D D*) == D, stable.
TEST(Spectral, RandomRoundTripProperty) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> g(0.2, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 12;
    const Polynomial D = random_stable(gen, n, 0.95) * g(gen);
    const SpectralFactor f = spectral_factorize(LaurentPolynomial::para_product(D));
    EXPECT_LT(f.residual, 1e-13) << "trial " << trial;
    EXPECT_TRUE(approx_equal(f.D, D, 1e-8 * max_abs(D))) << f.D.to_string() << " vs " << D.to_string();
    for (const Complex& z : f.D.roots()) EXPECT_LT(std::abs(z), 1.0);
  }
}

// High degree (80): LQG density of a repetitive-control design, B S_d S_d* B* + rho A A*.
TEST(Spectral, DegreeEighty) {
  std::mt19937 gen(3);
  const Polynomial D = random_stable(gen, 80, 0.97);
  const SpectralFactor f = spectral_factorize(LaurentPolynomial::para_product(D));
  EXPECT_LT(f.residual, 1e-13);
  for (const Complex& z : f.D.roots()) EXPECT_LT(std::abs(z), 1.0);
  EXPECT_TRUE(approx_equal(f.D, D, 1e-7 * max_abs(D)));

  const Polynomial A = repetitive(75) * Polynomial{1.0, -0.968};
  const Polynomial B{0.0, 0.0, 0.0, 0.0039};
  const LaurentPolynomial phi = LaurentPolynomial::para_product(B) + LaurentPolynomial::para_product(A) * 0.1;
  const SpectralFactor h = spectral_factorize(phi);
  EXPECT_EQ(h.D.degree(), 76);
  EXPECT_LT(h.residual, 1e-13);
  for (const Complex& z : h.D.roots()) EXPECT_LT(std::abs(z), 1.0);
}

}  // namespace
}  // namespace fesctl::poly

namespace fesctl::poly {
namespace {

// Property over 3000 random cases, half of them ill conditioned (A and B with a nearly
// shared root, distance 1e-2..1e-5, condition estimates up to ~1e12): the residual is
// checked inside solve_diophantine against its stated tolerance; here it must be at the
// rounding level of the products, 16 eps (max|A_cl| + max|A| max|R| + max|B| max|S|): the
// pivoted QR is backward stable at any condition (a bound, not a measured value).
TEST(Diophantine, ResidualAtRoundingLevelWellAndIllConditioned) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int ill_cases = 0;
  double worst_in_eps = 0.0;
  for (int trial = 0; trial < 3000; ++trial) {
    const bool ill = trial % 2 == 1;
    const int na = 2 + trial % 4, nb = 1 + trial % 3;
    std::vector<Complex> ra, rb;
    for (int i = 0; i < na; ++i) ra.emplace_back(-0.95 + 1.9 * uni(gen), 0.0);
    for (int i = 0; i < nb; ++i) rb.emplace_back(-0.95 + 1.9 * uni(gen), 0.0);
    if (ill) rb[0] = ra[0] + Complex(std::pow(10.0, -2.0 - 3.0 * uni(gen)), 0.0);
    const Polynomial A = Polynomial::from_roots(ra);
    const Polynomial B = Polynomial::from_roots(rb, 0.5 + uni(gen)).shifted(1 + trial % 2);
    std::vector<Complex> rc;
    for (int i = 0; i < A.degree() + B.degree() - 1; ++i) rc.emplace_back(-0.8 + 1.6 * uni(gen), 0.0);
    const Polynomial Acl = Polynomial::from_roots(rc);
    DiophantineSolution s;
    try {
      s = solve_diophantine(A, B, Acl);
    } catch (const NotCoprimeError&) {
      continue;  // closer than the coprimeness tolerance: refused, not solved
    }
    ill_cases += ill && s.condition_estimate > 1e6 ? 1 : 0;
    const double scale = max_abs(Acl) + max_abs(A) * max_abs(s.R) + max_abs(B) * max_abs(s.S);
    EXPECT_LE(s.residual, 16.0 * std::numeric_limits<double>::epsilon() * scale)
        << "trial " << trial << " condition " << s.condition_estimate;
    EXPECT_LE(s.residual, s.residual_tolerance);
    worst_in_eps = std::max(worst_in_eps, s.residual / (std::numeric_limits<double>::epsilon() * scale));
  }
  std::printf("[ residual ] worst residual / (eps scale) = %.2f over 3000 cases, %d with condition > 1e6\n",
              worst_in_eps, ill_cases);
  EXPECT_GT(ill_cases, 500);  // the ill-conditioned half is really ill conditioned
}

// A genuine factor with roots at 0.99999 (real, and a complex pair) is factorised, not
// rejected as a unit-circle root: phi on the circle is |D|^2 ~ 1e-10 there, far above rounding.
TEST(Spectral, GenuineFactorWithRootsAt0_99999) {
  const Polynomial D1 = Polynomial::from_roots({{0.99999, 0.0}, {0.5, 0.0}}) * 2.0;
  const SpectralFactor f1 = spectral_factorize(LaurentPolynomial::para_product(D1));
  EXPECT_TRUE(approx_equal(f1.D, D1, 1e-7)) << f1.D.to_string();
  EXPECT_LT(f1.max_root_radius, 1.0);
  EXPECT_LT(f1.residual, kSpectralRelativeTolerance);
  const Polynomial D2 =
      Polynomial::from_roots({std::polar(0.99999, 0.7), std::polar(0.99999, -0.7), {-0.3, 0.0}}) * 0.7;
  const SpectralFactor f2 = spectral_factorize(LaurentPolynomial::para_product(D2));
  EXPECT_TRUE(approx_equal(f2.D, D2, 1e-7)) << f2.D.to_string();
  EXPECT_LT(f2.max_root_radius, 1.0);
  EXPECT_NEAR(f2.max_root_radius, 0.99999, 1e-9);
}

// Property: 2000 random stable factors, degree 1..10, half with a root within 1e-3..1e-5 of
// the circle. Each is either recovered (strictly stable, residual below the tolerance) or —
// only when the true |D(e^{jw})|^2 at that root's angle is within 64 eps sum|phi_k| of zero,
// i.e. phi cannot be told from one with a circle root in double precision — refused as a
// unit-circle root. Nearly all must be recovered.
TEST(Spectral, RandomNearCircleProperty) {
  std::mt19937 gen(99);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int recovered = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % 10;
    std::vector<Complex> r;
    while (static_cast<int>(r.size()) < n) {
      const double mag = 0.05 + 0.9 * uni(gen);
      if (static_cast<int>(r.size()) + 2 <= n && uni(gen) < 0.5) {
        const Complex w = std::polar(mag, 0.1 + 3.0 * uni(gen));
        r.push_back(w);
        r.push_back(std::conj(w));
      } else {
        r.emplace_back(uni(gen) < 0.5 ? -mag : mag, 0.0);
      }
    }
    if (trial % 2 == 1) r[0] = r[0] / std::abs(r[0]) * (1.0 - std::pow(10.0, -3.0 - 2.0 * uni(gen)));
    if (r[0].imag() != 0.0) r[1] = std::conj(r[0]);
    const Polynomial D = Polynomial::from_roots(r) * (0.3 + 2.0 * uni(gen));
    const LaurentPolynomial phi = LaurentPolynomial::para_product(D);
    try {
      const SpectralFactor f = spectral_factorize(phi);
      ++recovered;
      EXPECT_LT(f.max_root_radius, 1.0) << "trial " << trial;
      EXPECT_LE(f.residual, kSpectralRelativeTolerance) << "trial " << trial;
      // Forward error: the factor's sensitivity grows as a root nears the circle (clusters
      // of near-circle roots amplify the 1e-9 backward error to ~1e-5).
      EXPECT_TRUE(approx_equal(f.D, D, (trial % 2 == 1 ? 1e-4 : 1e-7) * max_abs(D)))
          << "trial " << trial << ": " << f.D.to_string() << " vs " << D.to_string();
    } catch (const UnitCircleRootError&) {
      double scale = 0.0;
      for (int k = -n; k <= n; ++k) scale += std::abs(phi[k]);
      const double on_circle = std::norm(D.at_frequency(std::arg(r[0]), 1.0));
      EXPECT_LE(on_circle, 1e3 * std::numeric_limits<double>::epsilon() * scale) << "trial " << trial;
    }
  }
  EXPECT_GE(recovered, 1950);
}

}  // namespace
}  // namespace fesctl::poly
