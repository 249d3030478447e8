#pragma once
// The customised motor cadence controller session (thesis §5.7) on the virtual motorised
// ergometer, in the stages of §5.7.2:
//   1. Test PRBS: the PWM duty cycle follows a PRBS (no stimulation); an ARMAX model duty
//      -> the device's cadence samples (k^_omega omega_T, 20 ms) by the prediction-error
//      method after the first second (ident::identify), compared with (5.34); the same
//      fit on the EKF's down-sampled cadence is reported beside it;
//   2. design: the design file (pole placement, R̄_d = Delta, S̄_d = 1 + q^-1, incomplete
//      separation, plug-in repetitive controller) on the identified model, with N from
//      (5.33) for the reference cadence; refused when the margins fail;
//   3. Test C: constant reference, quadriceps-only stimulation, the plug-in switched on
//      part-way (bumpless: the RST coefficients change, the histories stay) and the pulse
//      width raised later; the built-in controller (isokinetic) on the same disturbance.
// Results are typed and serialised once (to_json).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/design/design.hpp"
#include "fesctl/sessions/common/ergometer_rig.hpp"
#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/motor_cadence/motor_cadence_config.hpp"

namespace fesctl::sessions {

/// Thesis (5.34): H_d = 0.3217 q^-3 / (1 - 0.4576 q^-1), Ts = 20 ms. Its DC gain is
/// 0.3217 / (1 - 0.4576) = 0.593 rpm/%; the thesis prints 1.16.
struct ThesisMotorModel {
  static constexpr double b0 = 0.3217;
  static constexpr double a1 = -0.4576;
  static constexpr int nk = 3;
  static constexpr double printed_dc_gain_rpm_per_percent = 1.16;
  static double dc_gain_rpm_per_percent() { return b0 / (1.0 + a1); }
};

struct MotorModel {
  std::vector<double> A, B, C;  ///< lowest power of q^-1 first
  int nk = 0;
  double Ts_s = 0.0;
  double dc_gain = 0.0;          ///< rpm per % duty cycle
  double time_constant_s = 0.0;  ///< -Ts / ln(-a_1) for a first-order A
  double fit_percent = 0.0;      ///< simulation fit on the data
  bool converged = false;
  std::string termination;
  std::string cadence_signal;  ///< "device": k^_omega omega_T, the device's 20 ms samples
  /// The same ARMAX fitted to the EKF's cadence (the controller's signal), for comparison.
  std::vector<double> ekf_cadence_A, ekf_cadence_B;
  double ekf_cadence_dc_gain = 0.0;
  /// Relative differences to (5.34): the pole a_1 and b_0 (coefficient by coefficient) and
  /// the DC gain against the formula's 0.593 and the printed 1.16.
  double a1_relative_to_5_34 = 0.0, b0_relative_to_5_34 = 0.0;
  double dc_gain_relative_to_5_34 = 0.0, dc_gain_relative_to_printed = 0.0;
  std::vector<double> t_s, u_percent, y_rpm, y_simulated_rpm;  ///< the record (Fig. 5.24)
  nlohmann::json to_json() const;
};

struct MotorDesignResult {
  explicit MotorDesignResult(design::Design d) : design(std::move(d)) {}
  design::Design design;
  int period_samples = 0;               ///< N of (5.33)
  std::optional<int> periods_to_10pct;  ///< the design's prediction (design::periods_to_10pct)
  std::vector<std::string> violations;  ///< margin_violations; empty: accepted
  nlohmann::json to_json() const;
};

struct CadenceVariation {
  double builtin = 0.0;          ///< built-in controller, the window before repetitive_on_s
  double feedback_only = 0.0;    ///< customised, same window
  double with_repetitive = 0.0;  ///< customised with the plug-in, the window before raise_at_s
};

struct MotorTestCResult {
  CadenceVariation cadence_variation_rpm;  ///< peak to peak of the EKF cadence in each window
  /// Half of cadence_variation_rpm: the amplitude of the variation, the measure the thesis
  /// states (§5.8: the customised controller reduces "the amplitude of the cadence variation
  /// ... to below 1 rpm"; §5.7: the built-in's variations "with an amplitude of 8 rpm").
  CadenceVariation cadence_amplitude_rpm;
  /// The same windows, peak to peak of the period-averaged cadence (N samples per period):
  /// the periodic part the plug-in acts on, without the non-periodic noise (the 1 % duty
  /// resolution, the EKF's cadence noise).
  CadenceVariation periodic_variation_rpm;
  std::optional<int> periods_to_10pct_measured;
  /// Peak to peak of the rider's active torque in the window before repetitive_on_s (the
  /// disturbance the controllers face; §5.7: at least 4 N m).
  double disturbance_torque_Nm = 0.0;
  double with_repetitive_after_raise_rpm = 0.0;  ///< the window before the end
  double mean_cadence_rpm = 0.0;                 ///< customised, with the plug-in window
  std::vector<double> periodic_amplitude_rpm;    ///< per period from switch-on (1st + 2nd harmonic)
  /// Standard deviation of the cadence about its period mean, plug-in window: the
  /// non-periodic part (the 1 % duty resolution, the EKF's cadence noise).
  double nonperiodic_std_rpm = 0.0;
  double switch_on_s = 0.0;  ///< when the plug-in was switched on
  bool completed = false;
  std::string stop_reason;
  ErgometerTrace customised, builtin;
  nlohmann::json to_json() const;
};

/// Test D: the plug-in on from the start; the reference changed part-way and the plug-in
/// redesigned in the loop for the new N (the delays only) and swapped in bumplessly.
struct MotorTestDResult {
  double reference_rpm = 0.0, changed_reference_rpm = 0.0;
  int period_samples_before = 0, period_samples_after = 0;
  int max_period_samples = 0;    ///< the delay line's size (test_d.lowest_reference_rpm)
  int redesigns = 0;             ///< swaps done in the loop (one per reference change)
  double redesign_time_s = 0.0;  ///< wall time of the last redesign and swap (steady_clock)
  /// Duty cycle change over the controller sample of the change, and the largest change
  /// between samples in the window before it (the same stimulation disturbance).
  double duty_step_at_change_percent = 0.0, largest_duty_step_before_percent = 0.0;
  double cadence_variation_before_rpm = 0.0, cadence_variation_after_rpm = 0.0;    ///< peak to peak
  double periodic_variation_before_rpm = 0.0, periodic_variation_after_rpm = 0.0;  ///< period-averaged
  double mean_cadence_after_rpm = 0.0;
  bool completed = false;
  std::string stop_reason;
  ErgometerTrace trace;
  nlohmann::json to_json() const;
};

/// The measured number of periods: per period of N samples from switch-on, the amplitude
/// of the cadence error's first and second harmonics (what the design's disturbance
/// sin(2 pi k/N) + 0.5 sin(4 pi k/N + 1) holds); the first p from which on every period up
/// the first period p at which the mean amplitude of periods p-2..p is below 10 % of the
/// mean amplitude of the periods in the window before switch-on (up to `until_s`).
/// amplitudes receives the per-period values.
std::optional<int> measured_periods_to_10pct(const ErgometerTrace& trace, int period_samples,
                                             double switch_on_s, double window_s, double until_s,
                                             std::vector<double>& amplitudes);

/// Peak to peak of the mean waveform of the whole periods of N samples in [from_s, to_s).
double periodic_peak_to_peak(const std::vector<double>& t_s, const std::vector<double>& values,
                             int period_samples, double from_s, double to_s);

/// Standard deviation of values about the mean waveform of the same whole periods.
double nonperiodic_std(const std::vector<double>& t_s, const std::vector<double>& values, int period_samples,
                       double from_s, double to_s);

struct MotorCadenceResult {
  SessionHeader header{"motor-cadence", "session motor-cadence"};
  nlohmann::json config;
  MotorModel model;
  std::optional<MotorDesignResult> design;
  std::optional<MotorTestCResult> test_c;
  std::optional<MotorTestDResult> test_d;
  nlohmann::json loop_timing;
  nlohmann::json to_json() const;
};

MotorModel run_motor_identification(const MotorCadenceConfig& config);
MotorDesignResult design_motor_controller(const MotorCadenceConfig& config, const MotorModel& model);
MotorTestCResult run_test_c(const MotorCadenceConfig& config, const MotorDesignResult& design,
                            nlohmann::json* timing);
MotorTestDResult run_test_d(const MotorCadenceConfig& config, const MotorDesignResult& design);

/// Figs. 5.24-5.26 into out_dir (svg via gnuplot when installed) and report.html; returns
/// the report's path.
std::string write_motor_cadence_report(const MotorCadenceResult& result, const std::string& out_dir,
                                       bool plots);

SessionDefinition motor_cadence_session();

}  // namespace fesctl::sessions
