#include "fesctl/simulation/ergometer_calibration_trial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "fesctl/devices/ergometer_calibration.hpp"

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

TEST(ErgometerCalibrationTrial, MotorMomentFitUnderTheBuiltInControllerIsBiasedLikeTheThesisColumn) {
  // The truth is the virtual device's constants (thesis Table 5.4, customised controller).
  // Under the built-in speed loop the weight makes the speed ripple; (5.8) drops J_c dw/dt
  // and the fitted k_ma comes out low, as the thesis's built-in-controller column does
  // (0.3226 vs 0.3389 N m: -4.8 %). The bias is far beyond the least-squares sigma: the
  // built-in loop holds the IR-compensated cadence, not the crank speed, constant, and the
  // dropped J_c dw/dt is in phase with the weight's moment.
  const MotorMomentCalibration& c = result().motor_moment_constant_speed;
  const plants::ErgometerTruth& t = result().truth;
  // The bias grows with the crank's inertia: -3.7 % with a 0.3 kg m^2 crank, -11.9 % with
  // the 0.95 kg m^2 that makes Test PRBS identify (5.34) (docs/ergometer.md). The thesis
  // does not give its crank's inertia; the sign and the order of magnitude are checked.
  const double k_ma_bias = c.k_ma / t.k_ma_Nm - 1.0;
  EXPECT_LT(k_ma_bias, -0.01);
  EXPECT_GT(k_ma_bias, -0.15);
  EXPECT_GT(std::abs(c.k_ma - t.k_ma_Nm), 3.0 * c.k_ma_std);  // a bias, not noise
  EXPECT_NEAR(c.k_mb, t.k_mb_Nm, 0.02);
  // M_s and the residual carry the same dropped J_c dw/dt: with the 0.95 kg m^2 crank M_s is
  // 16 % low and the residual 0.78 N m (0.3 kg m^2: within 10 %, 0.27 N m; the thesis's fit
  // 0.505 / 0.607 N m).
  EXPECT_NEAR(c.M_s, t.static_friction_Nm, 0.2 * std::abs(t.static_friction_Nm));
  EXPECT_GT(c.samples, 3000);
  EXPECT_LT(c.residual_std_Nm, 0.9);
}

TEST(ErgometerCalibrationTrial, MotorMomentFitWithTheCrankAccelerationRecoversTheTrueConstants) {
  // (5.7) with J_c dw/dt from the revolution harmonics of the absolute angle, the moment
  // count one signal time constant (2 ms) behind the crank. The truth is the virtual
  // device's constants; its friction is M_s sign(w) + k_f w exactly while the crank moves
  // (Karnopp stiction at rest), the form of (5.7).
  // Tolerance 2 sigma for each constant, not 1: sigma^2 (A'A)^-1 assumes white residuals,
  // and these are not (count quantisation, the ripple the three revolution harmonics
  // leave); and even for white residuals seven unbiased estimates all fall within 1 sigma
  // only with probability 0.68^7 = 7 %. Measured (printed above): k_ma 0.5, k_mb 0.8,
  // M_s 1.5, k_f 1.1 sigma.
  const MotorMomentCalibration& m = result().motor_moment;
  const plants::ErgometerTruth& t = result().truth;
  EXPECT_LE(std::abs(m.k_ma - t.k_ma_Nm), 2.0 * m.k_ma_std);
  EXPECT_LE(std::abs(m.k_mb - t.k_mb_Nm), 2.0 * m.k_mb_std);
  EXPECT_LE(std::abs(m.M_s - t.static_friction_Nm), 2.0 * m.M_s_std);
  EXPECT_LE(std::abs(m.k_f - t.damping_Nms), 2.0 * m.k_f_std);
  // J_c: the bare crank's inertia (ErgometerParameters::crank_inertia_kgm2, 0.425 kg m^2),
  // within 10 %.
  const double J_c = plants::ErgometerParameters{}.crank_inertia_kgm2;
  EXPECT_LE(std::abs(m.inertia_kgm2 - J_c), 0.1 * J_c);
  EXPECT_LT(m.residual_std_Nm, 0.5 * result().motor_moment_constant_speed.residual_std_Nm);
}

TEST(ErgometerCalibrationTrial, MomentLimitsAreRecoveredWithinTwoSigma) {
  // The staircases measure the limits with the calibrated moment (5.6); with k_ma
  // recovered they match the device's limits (5.12)-(5.13) within 2 sigma.
  const MomentLimitCalibration& l = result().moment_limits;
  const plants::ErgometerTruth& t = result().truth;
  EXPECT_LE(std::abs(l.k_lower_a - t.k_lower_a_Nm), 2.0 * l.k_lower_a_std);
  EXPECT_LE(std::abs(l.k_lower_b - t.k_lower_b_Nm), 2.0 * l.k_lower_b_std);
  EXPECT_LE(std::abs(l.k_upper_a - t.k_upper_a_Nm), 2.0 * l.k_upper_a_std);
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
