#include "simulation/ergometer_calibration_trial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "devices/ergometer_calibration.hpp"

namespace fesctl::simulation {
namespace {

const ErgometerCalibrationResult& result() {
  static const ErgometerCalibrationResult r = [] {
    ErgometerCalibrationResult x = run_ergometer_calibration(ErgometerCalibrationOptions{});
    std::cout << to_json(x).dump(2) << "\n";  // docs/ergometer.md quotes these numbers
    return x;
  }();
  return r;
}

TEST(ErgometerCalibrationTrial, MotorMomentConstantsAreRecoveredWithinTheirStandardDeviations) {
  // The truth is the virtual device's constants (thesis Table 5.4, customised controller).
  const MotorMomentCalibration& m = result().motor_moment;
  const plants::ErgometerTruth& t = result().truth;
  EXPECT_NEAR(m.k_ma, t.k_ma_Nm, 3.0 * m.k_ma_std);
  EXPECT_NEAR(m.k_mb, t.k_mb_Nm, 3.0 * m.k_mb_std);
  EXPECT_NEAR(m.M_s, t.static_friction_Nm, 3.0 * m.M_s_std);
  EXPECT_NEAR(m.k_f, t.damping_Nms, 3.0 * m.k_f_std);
  EXPECT_GT(m.samples, 3000);
  EXPECT_LT(m.residual_std_Nm, 0.6);  // the thesis's fit: 0.505 N m
}

TEST(ErgometerCalibrationTrial, MomentLimitConstantsAreRecovered) {
  const MomentLimitCalibration& l = result().moment_limits;
  const plants::ErgometerTruth& t = result().truth;
  EXPECT_NEAR(l.k_lower_a, t.k_lower_a_Nm, std::max(3.0 * l.k_lower_a_std, 0.003));
  EXPECT_NEAR(l.k_lower_b, t.k_lower_b_Nm, std::max(3.0 * l.k_lower_b_std, 0.1));
  EXPECT_NEAR(l.k_upper_a, t.k_upper_a_Nm, std::max(3.0 * l.k_upper_a_std, 0.003));
}

TEST(ErgometerCalibrationTrial, StaticCompensationAndCadenceReferenceFollowTheirFormulas) {
  const ErgometerCalibrationResult& r = result();
  // (5.11) by hand from the estimates: floor((-M_s - k_mb) / k_ma).
  EXPECT_EQ(r.static_compensation.scm,
            static_cast<int>(std::floor((-r.motor_moment.M_s - r.motor_moment.k_mb) / r.motor_moment.k_ma)));
  EXPECT_LE(r.static_compensation.moment_Nm, -r.motor_moment.M_s);
  // (5.17): floor(40 / k_omega / 0.75); the cadence reached is within one count below 40 rpm.
  const CadenceReferenceSetting& c = r.cadence_reference;
  EXPECT_EQ(c.cad_r, static_cast<int>(std::floor(40.0 / c.k_omega / 0.75)));
  EXPECT_LE(c.achieved_cadence_rpm, 40.0 + 0.3);
  EXPECT_GE(c.achieved_cadence_rpm, 40.0 - 0.75 * c.k_omega - 0.3);
}

TEST(ErgometerCalibration, SettingsInvertTheCalibrationsAsTheThesisWritesThem) {
  // Hand values with the thesis constants: scm for 3 N m: floor(3.135 / 0.3389) = 9;
  // lb_m for -13.37 N m: floor(-12 / -0.12) = 100 (the float quotient is 99.999...: the
  // floor of (5.14) is taken literally, so 99 or 100); ub_m for 6 N m: floor(40) = 40.
  const devices::ErgometerCalibration c;
  EXPECT_EQ(c.static_compensation_setting(3.0), 9);
  EXPECT_NEAR(c.lower_limit_setting(-13.37), 100, 1);
  EXPECT_EQ(c.lower_limit_setting(-1.0), 0);  // -1 N m is beyond the device's reach
  EXPECT_EQ(c.upper_limit_setting(6.01), 40);
  EXPECT_EQ(c.cadence_reference_setting(40.0, 1.1), 48);  // floor(48.48)
  EXPECT_DOUBLE_EQ(c.motor_moment_Nm(10), 3.389 - 0.135);
}

TEST(ErgometerCalibrationTrial, RejectsOptionsNamingTheValue) {
  ErgometerCalibrationOptions o;
  o.cadences_rpm = {30.0, 50.0};
  EXPECT_THROW(run_ergometer_calibration(o), std::invalid_argument);
  o.cadences_rpm = {-70.0, 30.0};
  try {
    run_ergometer_calibration(o);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-70"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fesctl::simulation
