#include "fesctl/control/self_tuning_torque.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "allocation_counter.hpp"
#include "fesctl/design/design.hpp"

namespace fesctl::control {
namespace {

constexpr double kTs_s = 1.5;  // one revolution at 40 rpm

design::DesignSpec torque_spec(double n_r, double n_o) {
  design::DesignSpec s;
  s.method = design::Method::pole_placement;
  s.Rd = {design::WeightingFactor::integrator()};
  s.Sd = {design::WeightingFactor::nyquist()};
  s.separation = design::Separation::incomplete;
  s.reference_rise_time_s = n_r * kTs_s;
  s.reference_order = 1;
  s.observer_rise_time_s = n_o * kTs_s;
  s.observer_order = 1;
  s.anti_windup = design::AntiWindup::deadbeat;
  return s;
}

// Property: the closed form equals the general pole-placement design (design::synthesize,
// Diophantine solver + pre-filter (2.54)) for every gain and pair of rise times.
TEST(SelfTuningTorque, ClosedFormEqualsGeneralPolePlacement) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> log_b(std::log(1e-3), std::log(0.5));
  std::uniform_real_distribution<double> rise(0.5, 12.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double b = std::exp(log_b(rng));
    const double n_r = rise(rng), n_o = rise(rng);
    const model::TransferFunction plant(poly::Polynomial{b}, poly::Polynomial{1.0}, 1, kTs_s);  // (6.10)
    const design::Design d = design::synthesize(plant, torque_spec(n_r, n_o));
    TorqueRst c;
    ASSERT_TRUE(design_torque_rst(b, rise_time_pole(n_r), rise_time_pole(n_o), c));
    const design::RstPolynomials& g = d.feedback_rst;
    for (int i = 0; i < 3; ++i) {
      const double ref = g.R[i];
      EXPECT_NEAR(c.R[static_cast<std::size_t>(i)], ref, 1e-12 * std::max(1.0, std::abs(ref))) << "R" << i;
    }
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(c.S[static_cast<std::size_t>(i)], g.S[i], 1e-12 * std::max(1.0, std::abs(g.S[i])))
          << "S" << i;
      EXPECT_NEAR(c.T[static_cast<std::size_t>(i)], g.T[i], 1e-12 * std::max(1.0, std::abs(g.T[i])))
          << "T" << i;
    }
    EXPECT_EQ(g.S.size() <= 2 && g.T.size() <= 2 && g.R.size() <= 3, true);
    EXPECT_EQ(g.A_aw.size(), 1);  // dead beat
  }
}

// By hand: b = 0.02, n_r = n_o = 1 (a = e^-1): c1 = -2/e, c2 = 1/e^2,
// s0 = (1 - 1/e)^2 / 0.04, r1 = (1 - 2/e - 1/e^2) / 2, T = (1 - 1/e)(1 - q^-1/e) / 0.02.
TEST(SelfTuningTorque, ClosedFormByHand) {
  const double e1 = std::exp(-1.0);
  TorqueRst c;
  ASSERT_TRUE(design_torque_rst(0.02, e1, e1, c));
  EXPECT_NEAR(c.S[0], (1 - e1) * (1 - e1) / 0.04, 1e-12);
  EXPECT_NEAR(c.R[1], 0.5 * (1 - 2 * e1 - e1 * e1) - 1.0, 1e-12);
  EXPECT_NEAR(c.T[0], (1 - e1) / 0.02, 1e-12);
  EXPECT_NEAR(c.T[1], -(1 - e1) * e1 / 0.02, 1e-12);
}

TEST(SelfTuningTorque, NoDesignForNonPositiveGain) {
  TorqueRst c;
  c.S = {42.0, 42.0};
  EXPECT_FALSE(design_torque_rst(0.0, 0.5, 0.5, c));
  EXPECT_FALSE(design_torque_rst(-0.01, 0.5, 0.5, c));
  EXPECT_FALSE(design_torque_rst(std::nan(""), 0.5, 0.5, c));
  EXPECT_EQ(c.S[0], 42.0);  // untouched
}

// Law: at a steady state (y = r, u constant) any design with integral action and unity gain
// keeps u (T(1) = S(1), R(1) = 0): the per-revolution coefficient change is bumpless.
TEST(SelfTuningTorque, CoefficientChangeAtSteadyStateIsBumpless) {
  Rst rst(design::RstPolynomials{}, 3);
  TorqueRst a, b;
  ASSERT_TRUE(design_torque_rst(0.05, rise_time_pole(6), rise_time_pole(4), a));
  ASSERT_TRUE(design_torque_rst(0.012, rise_time_pole(6), rise_time_pole(4), b));
  const std::array<double, 1> one{1.0};
  ASSERT_TRUE(rst.set_coefficients(a.R, a.S, a.T, one, 100.0, 500.0));
  rst.reset(230.0, 2.4, 2.4);
  EXPECT_NEAR(rst.step(2.4, 2.4), 230.0, 1e-9);
  ASSERT_TRUE(rst.set_coefficients(b.R, b.S, b.T, one, 100.0, 500.0));
  EXPECT_NEAR(rst.step(2.4, 2.4), 230.0, 1e-9);
}

// Model (6.6) simulated independently: y(k) = b(k) (u(k-1) - u_thr) + x(k), b falling with
// fatigue. The estimate follows b, the torque follows the reference model and u rises.
TEST(SelfTuningTorque, TracksReferenceModelAndCompensatesFatigue) {
  SelfTuningTorqueSettings s;
  s.threshold_us = 120.0;
  s.forgetting_factor = 0.98;
  s.initial_gain_Nm_per_us = 0.06;
  SelfTuningTorqueController c(s);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  const double r = 2.435;  // 10.2 W at 40 rpm (6.3)
  double u = s.threshold_us, y_model = 0.0, max_err = 0.0, u_early = 0.0;
  const double a_r = c.reference_pole();
  for (int k = 0; k < 400; ++k) {
    const double b = 0.02 * (1.0 - 0.4 * k / 400.0);  // fatigue: 40 % loss over the run
    const double y = b * (u - s.threshold_us) + noise(rng);
    if (k >= 60) max_err = std::max(max_err, std::abs(y - y_model));
    if (k == 60) u_early = u;
    if (k >= 60) {
      EXPECT_NEAR(c.gain_estimate(), b, 0.15 * b) << k;
    }
    y_model = a_r * y_model + (1.0 - a_r) * r;  // H_r (2.51), one revolution delay
    u = c.step(r, y);
  }
  EXPECT_LT(max_err, 0.25);
  EXPECT_GT(u, u_early + 20.0);  // the pulse width rose against fatigue
  EXPECT_GT(c.redesigns(), 390u);
}

TEST(SelfTuningTorque, HoldsDesignWhileGainEstimateIsNotTrustworthy) {
  SelfTuningTorqueSettings s;
  s.threshold_us = 100.0;
  s.initial_gain_Nm_per_us = 0.03;
  s.forgetting_factor = 0.9;
  SelfTuningTorqueController c(s);
  // a torque that falls as the pulse width rises: b^ goes negative, no redesign
  double u = s.threshold_us;
  for (int k = 0; k < 40; ++k) {
    const double y = -0.05 * (u - s.threshold_us) - 0.1;
    u = c.step(1.0, y);
    EXPECT_GE(u, s.threshold_us);
    EXPECT_LE(u, s.max_pulse_width_us);
  }
  EXPECT_LT(c.gain_estimate(), 0.0);
  EXPECT_FALSE(c.trusted());
  EXPECT_GT(c.held_designs(), 30u);
  EXPECT_GT(c.design_gain(), 0.0);  // the last accepted design stays
}

// W_r = 0: the pulse width comes down along H_r until it reaches u_thr, then the stimulation is
// switched off; the noise measured meanwhile (torque scatter with no stimulation) must not move
// b^ — on the regressor u(k-1) - u_thr = -u_thr it would. Golden of the switch-on by hand: from
// rest at the threshold (u(k-1) = u(k-2) = u_thr, r = y = 0 histories) R u = T r - S y gives
// u(k) = u_thr + t0 r(k) - s0 y(k) with y(k) = 0 (no stimulation in the revolution before),
// t0 = (1 - a_r)/b^ (2.54).
TEST(SelfTuningTorque, ZeroReferenceSwitchesStimulationOffAndBackOn) {
  SelfTuningTorqueSettings s;
  s.threshold_us = 120.0;
  s.initial_gain_Nm_per_us = 0.02;
  s.min_updates = 1000;  // the design stays the one for b^(0): the golden below uses it
  SelfTuningTorqueController c(s);
  const double r = 2.0;
  for (int k = 0; k < 30; ++k) c.step(r, 0.02 * (c.pulse_width_us() - s.threshold_us));
  ASSERT_TRUE(c.stimulating());
  ASSERT_GT(c.pulse_width_us(), 180.0);  // r / b = 100 us above the threshold
  // the descent: the pulse width falls, stays >= u_thr while stimulating, then goes off
  double last = c.pulse_width_us();
  int k = 0;
  for (; k < 60 && c.stimulating(); ++k) {
    const double u = c.step(0.0, 0.02 * (c.pulse_width_us() - s.threshold_us));
    if (c.stimulating()) {
      EXPECT_GE(u, s.threshold_us);
      EXPECT_LE(u, last + 1e-9);
      last = u;
    } else {
      EXPECT_EQ(u, 0.0);
    }
  }
  ASSERT_FALSE(c.stimulating()) << "still on after 60 revolutions at 0 W";
  EXPECT_GT(k, 3);  // not at once: along H_r
  const double b_off = c.gain_estimate();
  for (int j = 0; j < 20; ++j) EXPECT_EQ(c.step(0.0, j % 2 == 0 ? 0.3 : -0.3), 0.0) << j;
  EXPECT_EQ(c.gain_estimate(), b_off);
  EXPECT_EQ(c.off_revolutions(), 21u);
  const double a_r = std::exp(-1.0 / 6.0);  // t_r^{A_r} = 6 revolutions (2.55)
  const double u_on = c.step(r, 0.3);
  EXPECT_NEAR(u_on, 120.0 + (1.0 - a_r) * r / 0.02, 1e-9);
  EXPECT_TRUE(c.stimulating());
  EXPECT_EQ(c.gain_estimate(), b_off);  // the revolution just ended was not stimulated
}

// From rest at the threshold a 0 W reference leaves the output at u_thr: off at once.
TEST(SelfTuningTorque, ZeroReferenceFromRestIsOffAtOnce) {
  SelfTuningTorqueSettings s;
  s.threshold_us = 120.0;
  SelfTuningTorqueController c(s);
  EXPECT_EQ(c.step(0.0, 0.0), 0.0);
  EXPECT_FALSE(c.stimulating());
}

// Without off_at_zero_reference the lower bound is u_thr (the thesis' [u_thr, u_max]).
TEST(SelfTuningTorque, ZeroReferenceHoldsThresholdWhenSwitchingOffIsDisabled) {
  SelfTuningTorqueSettings s;
  s.threshold_us = 120.0;
  s.off_at_zero_reference = false;
  SelfTuningTorqueController c(s);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(c.step(0.0, 0.0), 120.0) << k;
  EXPECT_TRUE(c.stimulating());
}

TEST(SelfTuningTorque, StepAllocatesNothing) {
  SelfTuningTorqueController c(SelfTuningTorqueSettings{});
  c.step(1.0, 0.0);
  fesctl::testing::AllocationCounter counter;
  double u = 0.0;
  for (int k = 0; k < 100; ++k) u = c.step(k % 20 < 5 ? 0.0 : 1.0, 0.01 * (u - 100.0));  // off and on
  EXPECT_EQ(counter.count(), 0u);
}

TEST(SelfTuningTorque, SettingsNameTheBadValue) {
  SelfTuningTorqueSettings s;
  s.forgetting_factor = 1.5;
  try {
    SelfTuningTorqueController c(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("forgetting_factor = 1.5"), std::string::npos);
  }
  s = {};
  s.max_pulse_width_us = 50.0;
  EXPECT_THROW(SelfTuningTorqueController{s}, std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::control
