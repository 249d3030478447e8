#include "fesctl/design/lqg.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fesctl/design/polynomial_tools.hpp"
#include "fesctl/design/rise_time_polynomial.hpp"
#include "fesctl/design/weighting_factors.hpp"

namespace fesctl::design {
namespace {

// Schauer et al., at 2002 Tabelle 2, model M1, with R_d = 1 - q^-1, S_d = sinusoid at 5.24 rad/s,
// rho = 0.1, C from t_obs = 1 s (second order (2.56)).
LqgProblem m1_problem() {
  LqgProblem p;
  p.A = poly::Polynomial{1.0, -0.985};
  p.B_delayed = poly::Polynomial{0.0035}.shifted(3);
  p.Rd = WeightingFactor::integrator().polynomial(0.05);
  p.Sd = WeightingFactor::sinusoid(5.24).polynomial(0.05);
  p.rho = 0.1;
  p.C = rise_time_polynomial(1.0, 0.05, 2);
  return p;
}

std::complex<double> controller_at(const LqgSolution& s, double w, double Ts) {
  return -s.S_bar.at_frequency(w, Ts) / s.R_bar.at_frequency(w, Ts);
}

TEST(Lqg, SpectralFactorPolesEqualTheRiccatiClosedLoop) {
  // Octave: pkg load control; virtual plant q^-3 B S_d/(A R_d) in observer canonical form
  // (n = 5), [K,P,ev] = dlqr(Phi, Gam, H'*H, 0.1): ev = 0.979236 +- 0.017728j and three at 0.
  const LqgSolution s = solve_lqg(m1_problem());
  ASSERT_EQ(s.Dc.degree(), 2);
  const auto r = s.Dc.roots();
  ASSERT_EQ(r.size(), 2u);
  for (const auto& z : r) {
    EXPECT_NEAR(z.real(), 0.979236, 2e-6);
    EXPECT_NEAR(std::abs(z.imag()), 0.0177276, 2e-6);
  }
  // D_c D_c* reproduces (2.46).
  EXPECT_LT(s.spectral_residual, 1e-12);
}

TEST(Lqg, ControllerEqualsStateSpaceLqgWithKalmanPredictor) {
  // Octave (independent method): innovations model of (A R_d) y_v = q^-3 B S_d u_v + C e in
  // observer canonical form, LQ gain from dlqr, u_v(k) = -G (Phi x̂ + K e(k)),
  // G = (rho + Gam'P Gam)^-1 Gam'P; controller C_v(e^{jwTs}) = U_v/Y_v evaluated at w:
  struct Golden {
    double w, re, im;
  };
  const Golden g[] = {{0.1, -2.2434808798, -0.365256611456}, {0.5, -2.64895560503, -1.76342582181},
                      {1.0, -3.82748691249, -3.14771455563}, {2.0, -7.27855864416, -3.74364125663},
                      {5.24, -8.87324562173, 3.14163766419}, {10.0, -4.58670597529, 4.04420100156},
                      {30.0, -1.96080566141, 1.46281674875}};
  const LqgSolution s = solve_lqg(m1_problem());
  for (const Golden& x : g) {
    const auto c = controller_at(s, x.w, 0.05);
    EXPECT_NEAR(c.real(), x.re, 1e-8 * std::abs(x.re) + 1e-9) << "w = " << x.w;
    EXPECT_NEAR(c.imag(), x.im, 1e-8 * std::abs(x.im) + 1e-9) << "w = " << x.w;
  }
}

TEST(Lqg, ImpliedEquationHoldsAndClosedLoopIsDcC) {
  const LqgProblem p = m1_problem();
  const LqgSolution s = solve_lqg(p);
  EXPECT_FALSE(s.coupled);  // (C3), (C4) hold: Theorem 2.3.2
  const poly::Polynomial lhs = p.A * p.Rd * s.R_bar + p.B_delayed * p.Sd * s.S_bar;  // (2.47)
  EXPECT_TRUE(poly::approx_equal(lhs, s.Dc * p.C, 1e-12));
  EXPECT_LT(s.residual, 1e-12);
  // (2.48): deg(A R_d) + deg(q^-3 B S_d) - 1 - deg D_c = 2 + 5 - 1 - 2 = 4
  EXPECT_EQ(s.max_degree_C, 4);
}

TEST(Lqg, CoupledEquationsAgreeWithImpliedEquationWhenBothApply) {
  // Theorem 2.3.1 and Theorem 2.3.2 give the same optimal controller (second method).
  for (double rho : {0.01, 0.1, 1.0}) {
    for (int order : {1, 2}) {
      LqgProblem p = m1_problem();
      p.rho = rho;
      p.C = rise_time_polynomial(0.7, 0.05, order);
      const LqgSolution implied = solve_lqg(p, false);
      const LqgSolution coupled = solve_lqg(p, true);
      EXPECT_TRUE(coupled.coupled);
      EXPECT_TRUE(poly::approx_equal(implied.S_bar, coupled.S_bar, 1e-8 * max_abs_coeff(implied.S_bar)));
      EXPECT_TRUE(poly::approx_equal(implied.R_bar, coupled.R_bar, 1e-8 * max_abs_coeff(implied.R_bar)));
    }
  }
}

TEST(Lqg, CancellationUsesTheCoupledEquations) {
  // Cancelling the stable plant pole 0.985 (S_d = S̄_d A+) breaks (C4); Theorem 2.3.1 must be
  // used and its solution still satisfies (2.47) with A_cl = D_c C, which contains A+.
  LqgProblem p = m1_problem();
  p.Sd = p.Sd * poly::Polynomial{1.0, -0.985};
  const LqgSolution s = solve_lqg(p);
  EXPECT_TRUE(s.coupled);
  EXPECT_LT(s.residual, 1e-9);
  bool has_pole = false;
  for (const auto& z : s.Dc.roots()) has_pole |= std::abs(z - 0.985) < 1e-6;
  EXPECT_TRUE(has_pole) << "D_c must contain the cancelled factor A+";
  EXPECT_TRUE(all_inside_unit_circle(s.A_cl.roots()));
}

TEST(Lqg, ConditionC1FailsOnSharedUnstableFactor) {
  // An integrator in both R_d and S_d: A R_d and B S_d share z = 1.
  LqgProblem p = m1_problem();
  p.Sd = p.Sd * poly::Polynomial{1.0, -1.0};
  try {
    solve_lqg(p);
    FAIL() << "expected (C1) to fail";
  } catch (const LqgConditionError& e) {
    EXPECT_EQ(e.condition(), "C1");
    EXPECT_NE(std::string(e.what()).find("(C1)"), std::string::npos);
  }
}

TEST(Lqg, ConditionC2ChecksTheDisturbanceModel) {
  // Schauer et al., at 2002 (2): D = (1 - q^-1)(1 - 2 cos(f_d Ts) q^-1 + q^-2), R_d = Delta, S_d = D_s: holds.
  LqgProblem p = m1_problem();
  p.disturbance = p.Rd * p.Sd;
  EXPECT_NO_THROW(solve_lqg(p));
  // A disturbance at 3 rad/s that neither R_d nor B S_d absorbs violates (C2).
  p.disturbance = WeightingFactor::sinusoid(3.0).polynomial(0.05);
  try {
    solve_lqg(p);
    FAIL() << "expected (C2) to fail";
  } catch (const LqgConditionError& e) {
    EXPECT_EQ(e.condition(), "C2");
  }
}

TEST(Lqg, ObserverDegreeBound248) {
  LqgProblem p = m1_problem();
  p.C = rise_time_polynomial(1.0, 0.05, 2) * rise_time_polynomial(1.0, 0.05, 2) *
        rise_time_polynomial(1.0, 0.05, 1);  // degree 5 > 4
  try {
    solve_lqg(p);
    FAIL() << "expected (2.48) to fail";
  } catch (const LqgConditionError& e) {
    EXPECT_EQ(e.condition(), "2.48");
    EXPECT_NE(std::string(e.what()).find("deg C = 5"), std::string::npos);
  }
}

TEST(Lqg, RejectsNonPositiveRho) {
  LqgProblem p = m1_problem();
  p.rho = 0.0;
  EXPECT_THROW(solve_lqg(p), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::design
