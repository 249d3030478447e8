#include "fesctl/control/motor_assisted_cycling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "allocation_counter.hpp"

namespace fesctl::control {
namespace {

constexpr double kRadPerRpm = 2.0 * std::numbers::pi / 60.0;

// Golden by hand: a = 0.9, b = 2, p = 0.8: s0 = (1 + 0.9 - 1.6)/2 = 0.15,
// s1 = (0.64 - 0.9)/2 = -0.13, t0 = s0 + s1 = 0.02.
TEST(MotorAssistedCycling, CadencePiClosedFormByHand) {
  MotorCadencePi pi;
  ASSERT_TRUE(design_motor_cadence_pi(0.9, 2.0, 0.8, pi));
  EXPECT_NEAR(pi.s0, 0.15, 1e-15);
  EXPECT_NEAR(pi.s1, -0.13, 1e-15);
  EXPECT_NEAR(pi.t0, 0.02, 1e-15);
  EXPECT_FALSE(design_motor_cadence_pi(0.9, 0.0, 0.8, pi));
  EXPECT_FALSE(design_motor_cadence_pi(0.9, 2.0, 1.0, pi));
  EXPECT_FALSE(design_motor_cadence_pi(1.0, 2.0, 0.8, pi));
}

// Second method: the characteristic polynomial multiplied out here,
// (1 - a q^-1)(1 - q^-1) + b q^-1 (s0 + s1 q^-1), equals (1 - p q^-1)^2 for many a, b, p.
TEST(MotorAssistedCycling, CadencePiPlacesTheDoublePole) {
  for (double a : {0.0, 0.3, 0.95, 0.999})
    for (double b : {0.01, 0.19, 5.0})
      for (double p : {0.0, 0.5, 0.85}) {
        MotorCadencePi pi;
        ASSERT_TRUE(design_motor_cadence_pi(a, b, p, pi));
        EXPECT_NEAR(-(1.0 + a) + b * pi.s0, -2.0 * p, 1e-12);
        EXPECT_NEAR(a + b * pi.s1, p * p, 1e-12);
        EXPECT_NEAR(b * pi.t0, (1.0 - p) * (1.0 - p), 1e-12);  // unit static gain
      }
}

// Golden by /usr/bin/python3: J = 2.5, d = 0.45, Ts = 0.05: a = exp(-0.009) =
// 0.9910403787728836, b = (1 - a)/0.45 * 60/(2 pi) = 0.19012906753688547 rpm/(N m);
// t_r = 0.6 s: p = exp(-2 * 0.05/0.6) = 0.846481724890614.
TEST(MotorAssistedCycling, ModelPoleAndGain) {
  MotorCadenceModel m;
  m.inertia_kgm2 = 2.5;
  m.damping_Nms = 0.45;
  m.Ts_s = 0.05;
  EXPECT_NEAR(m.pole(), 0.9910403787728836, 1e-15);
  EXPECT_NEAR(m.gain_rpm_per_Nm(), 0.19012906753688547, 1e-14);
  EXPECT_NEAR(double_pole_for_rise_time(0.6, 0.05), 0.846481724890614, 1e-15);
  EXPECT_EQ(double_pole_for_rise_time(0.0, 0.05), 0.0);
}

// The motor loop on its own design model follows the reference model
// y_m(k) = 2p y_m(k-1) - p^2 y_m(k-2) + (1 - p)^2 r(k-1), computed here from the spec.
TEST(MotorAssistedCycling, MotorLoopFollowsItsReferenceModel) {
  MotorAssistSettings s;
  s.max_motor_torque_Nm = 1e6;  // unsaturated
  s.min_motor_torque_Nm = -1e6;
  MotorAssistedCycling c(s);
  const double a = s.model.pole(), b = s.model.gain_rpm_per_Nm(), p = c.motor_pole();
  double y = 0.0, ym1 = 0.0, ym2 = 0.0, r_prev = 0.0, u = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double ym = 2.0 * p * ym1 - p * p * ym2 + (1.0 - p) * (1.0 - p) * r_prev;
    EXPECT_NEAR(y, ym, 1e-9) << k;
    ym2 = ym1;
    ym1 = ym;
    const double r = 40.0;
    u = c.step(r, 0.0, 0.0, y, 0.0, 0.0).motor_torque_Nm;
    r_prev = r;
    y = a * y + b * u;
  }
  EXPECT_NEAR(y, 40.0, 0.05);
}

// Angles by hand: 0.1 .. 6.2 rad then a wrap; the first wrap starts a whole revolution, the
// second closes it with the mean of the samples in between.
TEST(MotorAssistedCycling, RevolutionMeanClosesAtTheWrap) {
  RevolutionMean m;
  EXPECT_FALSE(m.add(5.0, 100.0));  // partial revolution
  EXPECT_FALSE(m.add(0.1, 1.0));    // wrap: a whole revolution starts
  EXPECT_FALSE(m.add(3.0, 2.0));
  EXPECT_FALSE(m.add(6.2, 6.0));
  EXPECT_TRUE(m.add(0.05, 0.0));  // wrap: closes (1 + 2 + 6)/3 = 3
  EXPECT_DOUBLE_EQ(m.mean(), 3.0);
  EXPECT_EQ(m.revolutions(), 1u);
}

/// The crank J dω/dt = τ_M + m_A − d ω (1 ms Euler steps) and a rider whose torque is
/// g (u − u_thr) while stimulated; the controller runs every 50 ms.
struct TrikeSim {
  double J = 2.5, d = 0.45, g = 0.02, u_thr = 120.0;
  double omega = 40.0 * kRadPerRpm, angle = 0.0;
  double rider_torque(double u) const { return u > u_thr ? g * (u - u_thr) : 0.0; }
  void advance(double tau_M, double u) {
    for (int i = 0; i < 50; ++i) {
      omega += 1e-3 * (tau_M + rider_torque(u) - d * omega) / J;
      angle = std::fmod(angle + 1e-3 * omega, 2.0 * std::numbers::pi);
    }
  }
};

MotorAssistSettings trike_settings() {
  MotorAssistSettings s;
  s.model.inertia_kgm2 = 2.5;
  s.model.damping_Nms = 0.45;
  s.power.threshold_us = 120.0;
  s.power.initial_gain_Nm_per_us = 0.03;
  s.power.forgetting_factor = 0.98;
  return s;
}

// The two loops together: the cadence holds, the rider's power reaches its reference and
// the motor makes up the rest. Golden of the steady motor torque by hand: τ_M = d ω_r − W_r/ω_r
// = 0.45 * 4.18879 - 10/4.18879 = -0.50237 N m (the rider's 10 W exceed the 7.9 W of friction:
// the motor brakes).
TEST(MotorAssistedCycling, CadenceHoldsWhileRiderPowerTracksItsReference) {
  const MotorAssistSettings s = trike_settings();
  MotorAssistedCycling c(s);
  TrikeSim sim;
  c.reset(sim.d * sim.omega, 40.0);
  MotorAssistOutput o;
  double worst_rpm = 0.0;
  for (int k = 0; k < 6000; ++k) {  // 300 s
    o = c.step(40.0, 10.0, -1.0, sim.omega / kRadPerRpm, sim.angle, sim.rider_torque(o.pulse_width_us));
    sim.advance(o.motor_torque_Nm, o.pulse_width_us);
    if (k > 200) worst_rpm = std::max(worst_rpm, std::abs(sim.omega / kRadPerRpm - 40.0));
  }
  EXPECT_LT(worst_rpm, 1.0);
  EXPECT_NEAR(o.rider_power_W, 10.0, 0.2);
  EXPECT_NEAR(o.pulse_width_us, 120.0 + 10.0 / (40.0 * kRadPerRpm) / 0.02, 3.0);  // u_thr + m_Ar/g
  EXPECT_NEAR(o.motor_torque_Nm, -0.50237, 0.05);
  EXPECT_NEAR(c.power_loop().gain_estimate(), 0.02, 0.002);
}

TEST(MotorAssistedCycling, ThrottleSetsThePulseWidthAndTheMotorHoldsTheCadence) {
  MotorAssistedCycling c(trike_settings());
  TrikeSim sim;
  c.reset(sim.d * sim.omega, 40.0);
  MotorAssistOutput o;
  for (int k = 0; k < 2000; ++k) {
    o = c.step(40.0, 0.0, 250.0, sim.omega / kRadPerRpm, sim.angle, sim.rider_torque(o.pulse_width_us));
    EXPECT_EQ(o.pulse_width_us, 250.0);
    sim.advance(o.motor_torque_Nm, o.pulse_width_us);
  }
  EXPECT_NEAR(sim.omega / kRadPerRpm, 40.0, 0.5);
  // by hand: rider 0.02 * 130 = 2.6 N m; the motor gives d ω_r - 2.6 = -0.715 N m
  EXPECT_NEAR(o.motor_torque_Nm, 0.45 * 40.0 * kRadPerRpm - 2.6, 0.05);
  // released: the power loop starts from rest at the threshold (0 W: stimulation off)
  o = c.step(40.0, 0.0, -1.0, sim.omega / kRadPerRpm, sim.angle, 0.0);
  EXPECT_EQ(o.pulse_width_us, 120.0);
}

TEST(MotorAssistedCycling, StepAllocatesNothing) {
  MotorAssistedCycling c(trike_settings());
  TrikeSim sim;
  c.reset(sim.d * sim.omega, 40.0);
  MotorAssistOutput o;
  fesctl::testing::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    const double throttle = k < 1000 ? -1.0 : 200.0;
    o = c.step(40.0, k % 500 < 250 ? 0.0 : 8.0, throttle, sim.omega / kRadPerRpm, sim.angle,
               sim.rider_torque(o.pulse_width_us));
    sim.advance(o.motor_torque_Nm, o.pulse_width_us);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(MotorAssistedCycling, SettingsNameTheBadValue) {
  MotorAssistSettings s;
  s.model.damping_Nms = -1.0;
  try {
    MotorAssistedCycling c(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("damping_Nms = -1"), std::string::npos) << e.what();
  }
  s = MotorAssistSettings{};
  s.max_motor_torque_Nm = -20.0;
  EXPECT_THROW(MotorAssistedCycling{s}, std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::control
