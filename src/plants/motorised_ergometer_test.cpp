#include "fesctl/plants/motorised_ergometer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "allocation_counter.hpp"

namespace fesctl::plants {
namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * std::numbers::pi);

TEST(MotorisedErgometer, DutyCycleSteadyStateFollowsTheDcMotorEquations) {
  // Bare crank at 40 % duty: in steady state k_m i = -M_s - k_f w (5.7 with dw/dt = 0) and
  // w = (gamma U - i R) / k_v (5.2)-(5.3, di/dt = 0); solved by hand for w:
  //   w = (gamma U - R (-M_s) / k_m) / (k_v - R k_f / k_m).
  ErgometerParameters p;
  MotorisedErgometer e(p);
  e.set_mode(DriveMode::duty_cycle);
  e.set_duty_cycle(40);
  e.advance(10.0);
  const double km = p.motor_constant_Nm_per_A, R = p.armature_resistance_ohm;
  const double w =
      (0.4 * p.supply_V - R * (-p.truth.static_friction_Nm) / km) / (km - R * p.truth.damping_Nms / km);
  auto current = [&](double speed) {
    return -(p.truth.static_friction_Nm + p.truth.damping_Nms * speed) / km;
  };
  EXPECT_NEAR(e.true_cadence_rpm(), w * kRpmPerRadS, 0.05);
  // (5.4): omega_T = (u_a - i R^) / k^_v with the steady current.
  const double i = current(w);
  const double omega_T = (0.4 * p.supply_V - i * p.resistance_estimate_ohm) / p.velocity_constant_estimate_Vs;
  EXPECT_NEAR(e.sensed_cadence_rpm(), omega_T * kRpmPerRadS, 0.05);
  EXPECT_NEAR(e.motor_moment_Nm(), km * i, 0.01);
}

TEST(MotorisedErgometer, BuiltInSpeedLoopHoldsTheSensedCadenceNotTheTrueOne) {
  // cad_r = 53: omega_r_T = 0.75 * 53 = 39.75 rpm (Table 5.2). The PI loop removes the
  // error on omega_T; the true cadence differs by the IR-compensation bias:
  //   w = (k^_v omega_T - i (R - R^)) / k_v.
  ErgometerParameters p;
  MotorisedErgometer e(p);
  e.set_lower_limit(150);
  e.set_upper_limit(150);
  e.set_cadence_reference(53);
  e.advance(10.0);
  EXPECT_NEAR(e.sensed_cadence_rpm(), 39.75, 0.05);
  const double km = p.motor_constant_Nm_per_A;
  const double i = e.motor_moment_Nm() / km;
  const double w = (p.velocity_constant_estimate_Vs * 39.75 / kRpmPerRadS -
                    i * (p.armature_resistance_ohm - p.resistance_estimate_ohm)) / km;
  EXPECT_NEAR(e.true_cadence_rpm(), w * kRpmPerRadS, 0.05);
  EXPECT_NEAR(e.motor_moment_Nm(), -p.truth.static_friction_Nm - p.truth.damping_Nms * w, 0.02);
}

TEST(MotorisedErgometer, BareCrankSticksWhenTheDrivingMomentIsBelowTheStaticFriction) {
  // Karnopp stiction: a 2 kg weight gives at most 2 * 9.81 * 0.11 = 2.16 N m < |M_s| =
  // 3.97 N m (by hand), so once the duty-cycle-0 motor (a back-EMF brake) has stopped the
  // crank it stays exactly at rest, wherever it stopped (no creep, no chatter).
  ErgometerParameters p;
  MotorisedErgometer e(p);
  e.set_mode(DriveMode::duty_cycle);
  e.set_duty_cycle(0);
  e.set_calibration_weight_kg(2.0);
  e.start(170.0, 30.0);
  e.advance(3.0);
  EXPECT_EQ(e.true_cadence_rpm(), 0.0);
  const double angle_deg = e.true_angle_deg();
  e.advance(2.0);
  EXPECT_EQ(e.true_cadence_rpm(), 0.0);
  EXPECT_EQ(e.true_angle_deg(), angle_deg);
  // 6 kg (3.24 N m * 2 > 3.97 N m near the horizontal) breaks it loose again.
  e.set_calibration_weight_kg(6.0);
  e.advance(0.5);
  EXPECT_NE(e.true_angle_deg(), angle_deg);
}

TEST(MotorisedErgometer, SetPointConversionsAreThoseOfTheDevice) {
  const ErgometerParameters p;
  MotorisedErgometer e(p);
  e.set_lower_limit(100);  // (5.13): -0.12 * 100 - 1.37
  EXPECT_DOUBLE_EQ(e.lower_limit_Nm(), -13.37);
  e.set_upper_limit(40);   // (5.12): 0.15 * 40
  EXPECT_DOUBLE_EQ(e.upper_limit_Nm(), 6.0);
  e.set_static_compensation(9);  // (5.10): 0.3389 * 9 - 0.135
  EXPECT_DOUBLE_EQ(e.static_compensation_Nm(), 0.3389 * 9 - 0.135);
  e.set_cadence_reference(200);  // clamped to the device range 80
  EXPECT_DOUBLE_EQ(e.cadence_reference_T_rpm(), 60.0);
}

TEST(MotorisedErgometer, CalibrationWeightAndMomentCountsFollow59And56) {
  ErgometerParameters p;
  MotorisedErgometer e(p);
  e.set_calibration_weight_kg(4.0);
  e.set_lower_limit(150);
  e.set_upper_limit(150);
  e.set_cadence_reference(40);
  for (int k = 0; k < 500; ++k) {
    e.advance(0.02);
    const double phi = e.true_angle_deg() * std::numbers::pi / 180.0;
    // The load was computed at the start of the last control step (1 ms earlier).
    ASSERT_NEAR(e.load_moment_Nm(), -4.0 * 9.81 * 0.11 * std::cos(phi), 0.03);
  }
  // The count inverts (5.6) up to half a count (plus the device's 10 ms smoothing).
  const ErgometerSerialSample& s = e.last_serial_sample();
  EXPECT_GT(s.sequence, 490u);
  EXPECT_NEAR(0.5 * s.cadence_raw, e.sensed_cadence_rpm(), 0.5);
  EXPECT_NEAR(p.truth.k_ma_Nm * s.moment_raw + p.truth.k_mb_Nm, e.motor_moment_Nm(), 0.5 * p.truth.k_ma_Nm + 0.3);
}

TEST(MotorisedErgometer, SectorEventsAreReportedAtTheBordersWithinOnePoll) {
  ErgometerParameters p;
  MotorisedErgometer e(p);
  e.set_lower_limit(150);
  e.set_upper_limit(150);
  e.set_cadence_reference(53);
  e.start(5.0, 40.0);
  e.advance(3.0);
  SectorEvent ev;
  while (e.pop_sector_event(ev)) {}
  int events = 0;
  for (int k = 0; k < 400; ++k) {
    e.advance(0.01);
    while (e.pop_sector_event(ev)) {
      ++events;
      // The event is polled at most one poll period (at <= 45 rpm: 2.7 deg) after a border.
      const double borders[] = {0, 20, 60, 120, 200, 270};
      double nearest = 360.0;
      for (const double b : borders) nearest = std::min(nearest, std::fmod(e.true_angle_deg() - b + 360.0, 360.0));
      EXPECT_LE(nearest, 2.8);
    }
  }
  EXPECT_GE(events, 15);  // 4 s at ~40 rpm: 2.67 turns, 16 borders
  e.set_mode(DriveMode::duty_cycle);  // firmware bug of §5.3: no events in PWM mode
  e.set_duty_cycle(40);
  e.advance(2.0);
  EXPECT_FALSE(e.pop_sector_event(ev));
}

TEST(MotorisedErgometer, WithARiderAdvanceAllocatesNothing) {
  MotorisedErgometer e(ErgometerParameters{}, VirtualCyclist::preset("S1"));
  e.set_lower_limit(150);
  e.set_upper_limit(150);
  e.set_cadence_reference(53);
  e.advance(1.0);
  std::array<ChannelPulse, kMaxStimChannels> pulses{};
  pulses[0] = {50.0, 300.0};
  fesctl::testing::AllocationCounter counter;
  for (int k = 0; k < 50; ++k) e.advance(0.05, pulses);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(e.true_cadence_rpm(), 30.0);
}

}  // namespace
}  // namespace fesctl::plants
