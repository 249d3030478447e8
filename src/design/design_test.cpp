#include "fesctl/design/design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fesctl/design/design_test_support.hpp"
#include "fesctl/design/lqg.hpp"
#include "fesctl/design/polynomial_tools.hpp"

namespace fesctl::design {
namespace {

using namespace fesctl::design::testing;

// The equations every design must satisfy, whatever its method.
void expect_design_equations(const Design& d) {
  const auto& A = d.plant.A();
  const poly::Polynomial Bd = d.plant.delayed_numerator();
  // (2.12) with the factors (2.23)-(2.26): A_cl = A+ B+ Ā_cl.
  EXPECT_TRUE(poly::approx_equal(d.A_cl, d.A_plus * d.B_plus * d.A_cl_bar, 1e-9 * max_abs_coeff(d.A_cl)));
  // R monic, RST loop polynomial = A_cl A_t (up to the normalisation r_0 = 1).
  EXPECT_DOUBLE_EQ(d.rst.R[0], 1.0);
  const poly::Polynomial P = A * d.feedback_rst.R + Bd * d.feedback_rst.S;
  if (d.spec.gain_scale == 1.0) {
    const poly::Polynomial expected = d.A_cl * d.A_t * (1.0 / (d.R_bar[0] * d.Rd[0] * d.A_t[0]));
    EXPECT_TRUE(poly::approx_equal(P, expected, 1e-9 * max_abs_coeff(expected)));
  }
  // Unity reference gain T_r(1) = 1 (2.51). T_r(1) = B(1) T(1)/P(1) with P(1) = B(1) S(1)
  // small (poles near z = 1), so the floating-point value is good to ~1e-7 only.
  ASSERT_TRUE(d.analysis);
  EXPECT_NEAR(d.analysis->reference_gain, 1.0, 1e-6);
  // R_d divides R and S_d divides S (internal model is inside the controller).
  EXPECT_NO_THROW(exact_divide(d.rst.R, d.Rd, "R / R_d", 1e-9));
  EXPECT_NO_THROW(exact_divide(d.rst.S, d.Sd, "S / S_d", 1e-9));
}

TEST(DesignM1Lqg, ReproducesAt2002Bild12) {
  const Design d = design_controller(m1_plant(), m1_spec());
  expect_design_equations(d);
  ASSERT_TRUE(d.Dc && d.C);
  EXPECT_FALSE(d.coupled_equations);
  // LQG: A_cl = D_c C (2.47).
  EXPECT_TRUE(poly::approx_equal(d.A_cl, *d.Dc * *d.C, 1e-12));
  // Windup observer = D_c made monic (thesis §6.3).
  EXPECT_TRUE(poly::approx_equal(d.rst.A_aw, *d.Dc * (1.0 / (*d.Dc)[0]), 1e-12));
  // Bild 12: at 50 rpm = 5.24 rad/s the disturbance passes to the cadence (|S| = 1) and does
  // not reach the pulse width (|W| = 0): S̄_d = D_s is an internal model in S.
  const FrequencyPoint f = ClosedLoop(d.plant, d.rst).at(5.24);
  EXPECT_NEAR(std::abs(f.S), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(f.W), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(f.T), 0.0, 1e-9);
  // Integral action: |S(0)| = 0.
  EXPECT_NEAR(std::abs(ClosedLoop(d.plant, d.rst).at(1e-7).S), 0.0, 1e-5);
  const Analysis& a = *d.analysis;
  EXPECT_TRUE(a.stable);
  // Octave (pkg load control): L = minreal(tf(conv(Bd,S),conv(A,R),0.05)); margin(L) ->
  // gm = 10.2424485 at 2.632186576 rad/s (fzero on imag(L): 2.63218657875, 10.2424485236);
  // fzero on |L| - 1 of the polyval'd L: gain crossover 0.515640561007 rad/s with
  // pm = 60.0899587113 deg; fminbnd on -|S|: max |S| = 1.29169653459 at 1.06386733013 rad/s.
  // (Octave's margin() without minreal misses the gain crossover for this loop.)
  EXPECT_NEAR(a.margins.gain, 10.2424485236, 1e-7);
  EXPECT_NEAR(a.margins.w_phase_crossover_rad_s, 2.63218657875, 1e-7);
  EXPECT_NEAR(a.margins.phase_deg, 60.0899587113, 1e-6);
  EXPECT_NEAR(a.margins.w_gain_crossover_rad_s, 0.515640561007, 1e-8);
  EXPECT_NEAR(a.margins.delay_s, 60.0899587113 * std::numbers::pi / 180.0 / 0.515640561007, 1e-6);
  EXPECT_NEAR(a.margins.max_sensitivity, 1.29169653459, 1e-9);
  EXPECT_LT(a.margins.max_sensitivity, 2.0);  // thesis design goal s_m < 2
  // Reference model (2.56) with t_rF = 2 s: a realised 10-90 % rise time 3.36/3.2 t_r = 2.10 s
  // (hand), no overshoot of a critically damped model.
  EXPECT_NEAR(a.reference_step.rise_time_s, 2.10, 0.01);
  EXPECT_LT(a.reference_step.overshoot_pct, 1e-4);  // rounding of the dc gain (~1e-8)
  // Closed-loop poles: D_c (Octave dlqr: 0.979236 +- 0.017728j), C (double 0.852144) and the
  // reference model A_r (double 0.923116); Octave max(abs(roots(conv(A,R)+conv(Bd,S)))) =
  // 0.979396377015.
  EXPECT_NEAR(spectral_radius(a.closed_loop_poles), 0.979396377015, 1e-9);
}

TEST(DesignMotorCadence, ReproducesThesisSection57) {
  const Design d = design_controller(motor_plant(), motor_spec());
  expect_design_equations(d);
  // Thesis §5.7: "deg Ā_cl <= 5" by (2.39).
  EXPECT_EQ(d.max_degree, 5);
  // Incomplete separation: Ā_cl = A_r A_o and the pre-filter (2.54) has A_t = 1.
  EXPECT_EQ(d.A_t.degree(), 0);
  // Nyquist factor: measurement noise at pi/Ts gives no control action, |T| = |W| = 0 there.
  const FrequencyPoint fn = ClosedLoop(d.plant, d.rst).at(std::numbers::pi / 0.02);
  EXPECT_NEAR(std::abs(fn.T), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(fn.W), 0.0, 1e-12);
  // Octave: margin(tf(conv(Bd,S),conv(A,R),0.02)) -> gm = 3.037660325 at 26.82303587 rad/s,
  // pm = 65.22442716 deg at 7.769589685 rad/s; max |S| (200000-point grid) = 1.554930441.
  const Margins& m = d.analysis->margins;
  EXPECT_NEAR(m.gain, 3.037660325, 1e-6);
  EXPECT_NEAR(m.w_phase_crossover_rad_s, 26.82303587, 1e-5);
  EXPECT_NEAR(m.phase_deg, 65.22442716, 1e-5);
  EXPECT_NEAR(m.w_gain_crossover_rad_s, 7.769589685, 1e-5);
  EXPECT_NEAR(m.max_sensitivity, 1.554930441, 1e-6);
  // Closed-loop poles = roots of A_r (double at e^{-32*0.02}) and A_o (double at e^{-40*0.02}).
  for (const auto& z : d.analysis->closed_loop_poles) {
    const double r = std::abs(z);
    EXPECT_TRUE(std::abs(r - std::exp(-0.64)) < 1e-5 || std::abs(r - std::exp(-0.8)) < 1e-5) << r;
  }
  // The windup observer is A_o (§5.7).
  EXPECT_TRUE(poly::approx_equal(d.rst.A_aw, d.A_o, 1e-15));
}

TEST(DesignKnee, Ifac2000Table1GainScaling) {
  // Octave: margin(tf(conv(Bd,S),conv(A,R),0.1)):
  //   C1 gm = 6.684134775, pm = 71.67711478; C2 gm = 3.631932442, pm = 67.63183459;
  //   C3 gm = 7.263864884, pm = 78.87480289; max|S| 1.290572925, 1.451465215, 1.195784766.
  const double gm[] = {6.684134775, 3.631932442, 7.263864884};
  const double pm[] = {71.67711478, 67.63183459, 78.87480289};
  const double sm[] = {1.290572925, 1.451465215, 1.195784766};
  for (int c = 1; c <= 3; ++c) {
    const Design d = design_controller(knee_plant(), knee_spec(c));
    expect_design_equations(d);
    // A+ = A: the plant poles are cancelled (they are closed-loop poles, factors of S).
    EXPECT_TRUE(poly::approx_equal(d.A_plus, knee_plant().A(), 1e-9));
    EXPECT_NEAR(d.analysis->margins.gain, gm[c - 1], 1e-6) << "C" << c;
    EXPECT_NEAR(d.analysis->margins.phase_deg, pm[c - 1], 1e-5) << "C" << c;
    EXPECT_NEAR(d.analysis->margins.max_sensitivity, sm[c - 1], 1e-6) << "C" << c;
  }
  // The faster C2 has less gain margin; k_p = 0.5 doubles it (C3 = C2 with S, T halved).
  EXPECT_NEAR(gm[2] / gm[1], 2.0, 1e-6);
  // At a low-extension operating point the plant gain is ~5x larger (IFAC 2000 paper: "gain decreases by a
  // factor of approximately 5-15"): C2 loses stability, C1 and C3 keep it.
  const model::TransferFunction high_gain = knee_plant(5.0);
  EXPECT_TRUE(ClosedLoop(high_gain, design_controller(knee_plant(), knee_spec(1)).rst).stable());
  EXPECT_FALSE(ClosedLoop(high_gain, design_controller(knee_plant(), knee_spec(2)).rst).stable());
  EXPECT_TRUE(ClosedLoop(high_gain, design_controller(knee_plant(), knee_spec(3)).rst).stable());
}

TEST(DesignPolePlacement, AdmissibleDegree239IsChecked) {
  // Knee with A+ = A: Ā = 1 - q^-1, B̄ = b q^-2, so deg Ā_cl <= 1 + 2 - 1 = 2; a fourth-order
  // Ā_cl (incomplete separation with two second-order factors) is rejected.
  DesignSpec s = knee_spec(1);
  s.separation = Separation::incomplete;
  try {
    synthesize(knee_plant(), s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(2.39)"), std::string::npos) << e.what();
  }
}

TEST(DesignPolePlacement, DiophantineIdentityForManyPlants) {
  // Property: Ā R̄ + B̄ S̄ = Ā_cl for random stable and unstable plants (fixed seed).
  std::uint32_t state = 12345u;
  auto uniform = [&](double lo, double hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (state >> 8) / static_cast<double>(1u << 24);
  };
  for (int trial = 0; trial < 40; ++trial) {
    const poly::Polynomial A = poly::Polynomial::from_roots({uniform(-0.9, 1.2), uniform(-0.5, 0.95)});
    const poly::Polynomial B{uniform(0.1, 2.0), uniform(-0.5, 0.5)};
    const model::TransferFunction plant(B, A, 1 + trial % 3, 0.05);
    DesignSpec s;
    s.method = Method::pole_placement;
    s.separation = trial % 2 ? Separation::complete : Separation::incomplete;
    s.observer_rise_time_s = 0.3;
    s.reference_rise_time_s = 0.5;
    s.closed_loop_rise_time_s = 0.4;
    if (trial % 4 == 0) s.Sd = {WeightingFactor::nyquist()};
    const Design d = design_controller(plant, s);
    EXPECT_LT(d.diophantine_residual, 1e-9) << "trial " << trial;
    expect_design_equations(d);
    EXPECT_TRUE(d.analysis->stable) << "trial " << trial;
  }
}

TEST(DesignPolePlacement, CancelledZerosAndPolesBecomeControllerFactors) {
  // Plant (1 + 0.5 q^-1) q^-1 / ((1 - 0.6 q^-1)(1 + 0.7 q^-1)): the zero -0.5 and the pole 0.6 are
  // well damped (|z| < 0.9; damping 0.215 and 1 >= 0.2), the pole -0.7 is not (0.113, hand:
  // -ln 0.7/hypot(ln 0.7, pi)). (2.23)-(2.24): B+ divides R, A+ divides S, both are closed-loop
  // poles, and T_r still equals the reference model with unity gain.
  const model::TransferFunction plant(poly::Polynomial{1.0, 0.5},
                                      poly::Polynomial{1.0, -0.6} * poly::Polynomial{1.0, 0.7}, 1, 0.05);
  DesignSpec s;
  s.method = Method::pole_placement;
  s.cancel = Cancellation::well_damped;
  s.cancel_max_radius = 0.9;
  s.cancel_min_damping = 0.2;
  s.closed_loop_rise_time_s = 0.3;
  s.reference_rise_time_s = 0.5;
  const Design d = design_controller(plant, s);
  expect_design_equations(d);
  EXPECT_TRUE(poly::approx_equal(d.B_plus, poly::Polynomial{1.0, 0.5}, 1e-9));
  EXPECT_TRUE(poly::approx_equal(d.A_plus, poly::Polynomial{1.0, -0.6}, 1e-9));
  EXPECT_NO_THROW(exact_divide(d.rst.R, d.B_plus, "R / B+", 1e-9));
  EXPECT_NO_THROW(exact_divide(d.rst.S, d.A_plus, "S / A+", 1e-9));
  EXPECT_NO_THROW(exact_divide(d.A_cl, d.A_plus * d.B_plus, "A_cl / A+ B+", 1e-9));
  const ClosedLoop loop(d.plant, d.rst);
  for (double w : {0.5, 3.0, 20.0}) {
    const auto hr = d.H_r_num.at_frequency(w, 0.05) / d.H_r_den.at_frequency(w, 0.05);
    EXPECT_NEAR(std::abs(loop.at(w).Tr - hr), 0.0, 1e-9) << w;  // model matching (2.50)
  }
  // Cancelling all zeros of a plant with an unstable zero keeps that zero in B-.
  const model::TransferFunction nmp(poly::Polynomial{1.0, -1.5}, poly::Polynomial{1.0, -0.6}, 1, 0.05);
  s.cancel = Cancellation::zeros;
  const Design e = design_controller(nmp, s);
  EXPECT_EQ(e.B_plus.degree(), 0);
  expect_design_equations(e);
}

TEST(DesignLqg, CancellingTheWellDampedPoleKeepsEquations) {
  DesignSpec s = m1_spec();
  s.cancel = Cancellation::poles;  // A+ = 1 - 0.985 q^-1 into S_d: (C4) fails, Theorem 2.3.1
  const Design d = design_controller(m1_plant(), s);
  EXPECT_TRUE(d.coupled_equations);
  expect_design_equations(d);
  EXPECT_TRUE(d.analysis->stable);
}

TEST(MarginViolations, ThesisGoalSmBelowTwo) {
  const Design m1 = design_controller(m1_plant(), m1_spec());
  EXPECT_TRUE(margin_violations(*m1.analysis).empty());
  // Dead-beat knee design (Ā_cl = 1, A+ = A): (1 - q^-1)(1 + r̄_1 q^-1) + s̄_0 b q^-2 = 1 gives
  // r̄_1 = 1 (hand), so S = Ā R̄ = 1 - q^-2 with max |S| = 2 at w = pi/(2 Ts): s_m < 2 fails.
  DesignSpec s = knee_spec(2);
  s.reference_rise_time_s = 0.15;
  s.closed_loop_rise_time_s = 0.0;
  const Design fast = design_controller(knee_plant(), s);
  EXPECT_NEAR(fast.analysis->margins.max_sensitivity, 2.0, 1e-9);
  EXPECT_NEAR(fast.analysis->margins.w_max_sensitivity_rad_s, std::numbers::pi / 0.2, 1e-4);
  // The peak is 2 exactly (by hand), so whether "s_m < 2" holds is decided by rounding; a
  // bound just below 2 makes the check about the requirement, not the last bit.
  MarginRequirements just_below;
  just_below.max_sensitivity = 2.0 - 1e-9;
  const std::vector<std::string> v = margin_violations(*fast.analysis, just_below);
  ASSERT_FALSE(v.empty());
  EXPECT_NE(v.front().find("max|S|"), std::string::npos) << v.front();
  MarginRequirements strict;
  strict.min_phase_margin_deg = 80.0;
  EXPECT_FALSE(margin_violations(*m1.analysis, strict).empty());
}

TEST(DesignSpecValidation, NamesTheField) {
  DesignSpec s = m1_spec();
  s.rho = -1.0;
  try {
    synthesize(m1_plant(), s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rho = -1"), std::string::npos) << e.what();
  }
  s = m1_spec();
  s.u_min = 5.0;
  s.u_max = 1.0;
  EXPECT_THROW(synthesize(m1_plant(), s), std::invalid_argument);
  s = m1_spec();
  s.separation = Separation::incomplete;
  EXPECT_THROW(synthesize(m1_plant(), s), std::invalid_argument);
  s = m1_spec();
  s.gain_scale = 0.0;
  EXPECT_THROW(synthesize(m1_plant(), s), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::design
