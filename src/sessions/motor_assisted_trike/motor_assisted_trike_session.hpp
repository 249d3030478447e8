#pragma once
// Motor-assisted FES cycling on the virtual trike (thesis §4.4.2, Figs. 4.9 and 4.11): the
// virtual cyclist (plants/virtual_cyclist.hpp, the rider-trike-trainer model of the isotonic
// cadence session) with an auxiliary motor at the crank (its external torque), run by the
// cycling rig (sessions/common/cycling_rig.hpp) on the simulated devices:
//   throttle phase (Fig. 4.9): the pulse width set by hand (the throttle's settings), the
//     motor holds the cadence and makes up what the legs do not deliver;
//   power phase (Fig. 4.11): the fast motor cadence loop and the slow stimulation power loop
//     of control/motor_assisted_cycling.hpp; the rider's power follows its reference while
//     the cadence holds; a step in the trainer's load is absorbed by the motor.
// Results are typed and serialised once (to_json).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/motor_assisted_trike/motor_assisted_trike_config.hpp"

namespace fesctl::sessions {

/// Per motor-loop period (50 ms) and per revolution, what the loops did.
struct TrikeTrace {
  std::vector<double> t_s, cadence_rpm, reference_rpm, motor_torque_Nm, pulse_width_us, rider_torque_Nm;
  std::vector<double> rev_t_s, rev_rider_power_W, rev_reference_W, rev_motor_power_W, rev_pulse_width_us,
      rev_cadence_rpm;
};

struct TrikeCadenceResult {
  double reference_rpm = 0.0;
  double mean_rpm = 0.0;
  double rms_error_rpm = 0.0;
  double max_abs_error_rpm = 0.0;
  nlohmann::json to_json() const;
};

/// One constant-reference stretch of the power phase, after settle_revolutions.
struct TrikePowerPlateau {
  double from_s = 0.0, to_s = 0.0;
  double reference_W = 0.0;
  double mean_W = 0.0;         ///< the rider's revolution-mean power (measured torque crank)
  double rms_error_W = 0.0;    ///< revolution means against the reference
  double motor_power_W = 0.0;  ///< mean ω τ_M (negative: the motor brakes)
  double pulse_width_us = 0.0;
  double resistance_factor = 1.0;
  nlohmann::json to_json() const;
};

struct TrikeRiderPowerResult {
  double rms_error_W = 0.0;  ///< over every plateau's settled revolutions
  std::vector<TrikePowerPlateau> plateaus;
  nlohmann::json to_json() const;
};

struct TrikeThrottleSetting {
  double pulse_width_us = 0.0;
  double rider_torque_Nm = 0.0;  ///< revolution-mean torque, second half of the setting
  double rider_power_W = 0.0;    ///< mean over the second half of the setting
  double motor_power_W = 0.0;
  double cadence_mean_rpm = 0.0;
  nlohmann::json to_json() const;
};

struct TrikePhaseRun {
  bool completed = false;
  std::string stop_reason;
  TrikeTrace trace;
};

struct MotorAssistedTrikeResult {
  SessionHeader header{"motor-assisted-trike", "session motor-assisted-trike"};
  nlohmann::json config;
  double threshold_us_true = 0.0;  ///< the rider's: min over the channels of threshold charge / current
  /// The power loop's u_thr and b^(0), and where they came from ("throttle": the zero and the
  /// slope of the straight line (6.6) through the throttle settings' revolution-mean torques;
  /// "file": the file's values).
  double threshold_us = 0.0, initial_gain_Nm_per_us = 0.0;
  std::string threshold_source;
  std::optional<TrikePhaseRun> throttle_run;
  std::vector<TrikeThrottleSetting> throttle;
  TrikePhaseRun power_run;
  TrikeCadenceResult cadence;  ///< the power phase, from its second revolution on
  TrikeRiderPowerResult rider_power;
  double motor_power_W = 0.0;  ///< mean over the power phase
  double final_gain_Nm_per_us = 0.0;
  std::size_t redesigns = 0, held_designs = 0, off_revolutions = 0;
  nlohmann::json to_json() const;
};

/// Runs both phases on the simulated devices; throws std::invalid_argument for bad input.
MotorAssistedTrikeResult run_motor_assisted_trike(const MotorAssistedTrikeConfig& config,
                                                  const std::string& log_dir);

/// fig_4_9_throttle.svg, fig_4_11_power.svg (gnuplot when installed) and report.html; returns its path.
std::string write_motor_assisted_trike_report(const MotorAssistedTrikeResult& result,
                                              const std::string& out_dir, bool plots);

SessionDefinition motor_assisted_trike_session();

}  // namespace fesctl::sessions
