#pragma once
// The signal calibration of thesis §5.4.1 run on the virtual motorised ergometer without a
// rider:
//   motor moment  a 4 kg weight on one crank arm, m_L = -4 kg 9.81 m/s^2 0.11 m cos(phi)
//                 (5.9), the built-in controller at -50, -30, 30, 50 rpm; least squares on
//                 (5.7)-(5.8) (in the form of (5.6)) for k_ma, k_mb, M_s, k_f; the angle and
//                 cadence come from the crank EKF with the absolute sensor (configuration 2).
//                 The built-in controller does not hold the speed constant under the
//                 weight, so the fit keeps J_c dw/dt of (5.7) as a nuisance regressor; the
//                 constant-speed fit of (5.8) is reported too (it shows the few-per-cent bias
//                 of the thesis's built-in-controller column of Table 5.4);
//   static compensation  scm = floor((M^_s - k_mb) / k_ma) (5.11) for M^_s = -M_s;
//   moment limits  an investigator pedalling at 30 rpm; cad_r = 0, ub_m = 0 and a lb_m
//                 staircase: mean(m_M^C*) - M^_s = m_lower = k_lower_a lb_m + k_lower_b
//                 (5.13); cad_r = 80, lb_m = 0 and an ub_m staircase: m_upper = k_upper_a ub_m
//                 (5.12); least squares;
//   cadence reference  cad_r = floor(omega_r / k_omega / 0.75) (5.17) for omega_r = 40 rpm
//                 with the k_omega the EKF estimated, and the cadence that results.
// Each estimate carries its least-squares standard deviation sigma^2 (A'A)^-1 with
// sigma^2 = RSS / (n - p). Design/evaluation code: allocates, throws on bad options.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/plants/motorised_ergometer.hpp"

namespace fesctl::simulation {

struct ErgometerCalibrationOptions {
  double weight_kg = 4.0;
  std::vector<double> cadences_rpm{-50.0, -30.0, 30.0, 50.0};
  double settle_s = 5.0;
  double record_s = 20.0;
  std::vector<int> lower_steps{0, 25, 50, 75, 100};
  std::vector<int> upper_steps{0, 20, 40, 60, 80};
  double step_hold_s = 4.0;
  double step_average_s = 2.0;
  double pedalling_rpm = 30.0;
  plants::ErgometerParameters device;  ///< the virtual device and its true constants
  void validate() const;
};

struct MotorMomentCalibration {
  double k_ma = 0.0, k_mb = 0.0, M_s = 0.0, k_f = 0.0;
  double k_ma_std = 0.0, k_mb_std = 0.0, M_s_std = 0.0, k_f_std = 0.0;
  double inertia_kgm2 = 0.0, inertia_std_kgm2 = 0.0;  ///< J_c (nuisance; 0 when not fitted)
  double moment_delay_s = 0.0;  ///< lag of the moment count behind the crank (fitted; 0 when not)
  double residual_std_Nm = 0.0;
  int samples = 0;
};

struct MomentLimitCalibration {
  double k_lower_a = 0.0, k_lower_b = 0.0, k_upper_a = 0.0;
  double k_lower_a_std = 0.0, k_lower_b_std = 0.0, k_upper_a_std = 0.0;
};

struct StaticCompensationSetting {
  int scm = 0;
  double moment_Nm = 0.0;  ///< k_ma scm + k_mb with the estimated constants (5.10)
};

struct CadenceReferenceSetting {
  double cadence_rpm = 40.0;
  double k_omega = 0.0;        ///< EKF estimate at the isokinetic run
  int cad_r = 0;               ///< (5.17)
  double achieved_cadence_rpm = 0.0;  ///< true mean cadence with that cad_r
};

/// Figs. 5.8-5.9: per serial sample of the four runs, the calibrated moment m_M^C* and the
/// moment the fitted model says the motor gave, -(M_s sign(w) + k_f w + m_L) (+ J_c dw/dt
/// for the fit that keeps it).
struct MotorMomentTrace {
  std::vector<double> t_s, cadence_setting_rpm, measured_Nm, reference_Nm;
};

/// Fig. 5.10: m_M^C* - M^_s per serial sample of a limit staircase, with the setting.
struct LimitStaircaseTrace {
  std::vector<double> t_s, level, moment_minus_compensation_Nm;
};

/// One t_k step of a calibration run as the journal records it: the device's signals,
/// the EKF's estimates and the virtual device's truth.
struct ErgometerCalibrationSample {
  std::string stage;  ///< moment_minus50rpm, ..., lower_limit, upper_limit, cadence_reference
  double t_s = 0.0;
  double setting = 0.0;  ///< cadence (rpm), lb_m / ub_m, or cad_r of the stage
  int cadence_raw = 0, moment_raw = 0, angle_count = 0;
  double ekf_angle_deg = 0.0, ekf_cadence_rpm = 0.0, ekf_k_omega = 0.0;
  double true_angle_deg = 0.0, true_cadence_rpm = 0.0, true_motor_moment_Nm = 0.0;
  double load_moment_Nm = 0.0, pedalling_torque_Nm = 0.0;
};
using CalibrationObserver = std::function<void(const ErgometerCalibrationSample&)>;

struct ErgometerCalibrationResult {
  MotorMomentCalibration motor_moment;                ///< (5.7) with J_c dw/dt kept
  MotorMomentCalibration motor_moment_constant_speed;  ///< (5.8) as printed (dw/dt = 0)
  MotorMomentTrace motor_moment_trace;                 ///< of motor_moment (not serialised)
  MotorMomentTrace motor_moment_constant_speed_trace;
  LimitStaircaseTrace lower_limit_trace, upper_limit_trace;
  MomentLimitCalibration moment_limits;
  StaticCompensationSetting static_compensation;
  CadenceReferenceSetting cadence_reference;
  plants::ErgometerTruth truth;
};

/// on_sample (optional) sees every t_k step of every run, as it runs (the journals).
ErgometerCalibrationResult run_ergometer_calibration(const ErgometerCalibrationOptions& options,
                                                     const CalibrationObserver& on_sample = {});

nlohmann::json to_json(const ErgometerCalibrationResult& result);

}  // namespace fesctl::simulation
