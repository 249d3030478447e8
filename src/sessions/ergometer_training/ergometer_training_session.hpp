#pragma once
// The training modes with the ergometer's built-in controller (thesis §5.6) on the virtual
// motorised ergometer, on the 5 ms rig of sessions/common/ergometer_rig.hpp:
//   ergometer-isokinetic  passive cycling, then stimulation at the manual intensity while
//                         the motor holds the cadence (Fig. 5.21); the active torque from
//                         the passive-torque table (5.28)-(5.29);
//   ergometer-isotonic    base cadence and resisting moment m_R = m_lower + M^_s (5.32),
//                         steps of m_R and the cadence's answer (Fig. 5.22).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/common/ergometer_rig.hpp"
#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/ergometer_training/ergometer_training_config.hpp"

namespace fesctl::sessions {

/// Thesis Table 5.6 (seed 002 §5.6.1: 20 Hz, 150 ms activation and relaxation delay):
/// right quadriceps 60-185 deg, left quadriceps 240-5, right hamstrings 210-360, left
/// hamstrings 30-180, mapped into the virtual rig's crank angle as angle + offset_deg. The
/// offset is 0: Table 5.6 and the subject S1's Table 6.1 (the virtual S1's own pattern) are
/// on the same ergometer, whose crank angle (5.9), Fig. 5.7, the virtual device uses. The
/// currents stay the subject's (Table 5.6's 40/35 mA are the intact investigator's; the
/// virtual paraplegic subject's recruitment is tuned for its own). Channels, sides and limits
/// are those of the subject's pattern; throws std::invalid_argument when it lacks a muscle.
stim::PatternSettings table_5_6_pattern(const std::string& subject, double offset_deg = 0.0);

struct IsokineticResult {
  SessionHeader header{"ergometer-isokinetic", "session ergometer-isokinetic"};
  nlohmann::json config;
  double cadence_variation_rpm = 0.0;          ///< peak to peak of the EKF cadence after the passive phase
  double passive_cadence_variation_rpm = 0.0;  ///< the same from 5 s to the end of the passive phase
  double mean_cadence_rpm = 0.0;
  double active_torque_Nm = 0.0;       ///< mean of (5.29) from the EKF's moment and angle
  double active_torque_true_Nm = 0.0;  ///< the rider's muscle torque, same window
  bool completed = false;
  std::string stop_reason;
  nlohmann::json loop_timing;
  ErgometerTrace trace;
  std::vector<double> active_torque_estimate_Nm;  ///< per trace row (0 before the table exists)
  nlohmann::json to_json() const;
};

struct ResistanceStepAnswer {
  double t_s = 0.0;
  double resisting_moment_before_Nm = 0.0, resisting_moment_after_Nm = 0.0;
  double mean_cadence_before_rpm = 0.0, mean_cadence_after_rpm = 0.0;
};

struct IsotonicErgometerResult {
  SessionHeader header{"ergometer-isotonic", "session ergometer-isotonic"};
  nlohmann::json config;
  std::vector<ResistanceStepAnswer> steps;
  bool completed = false;
  std::string stop_reason;
  nlohmann::json loop_timing;
  ErgometerTrace trace;
  nlohmann::json to_json() const;
};

/// dial: the manual intensity from a dial (clamp(dial, 0, 1) * max pulse width of the
/// loop, manual_intensity.hpp) instead of the file's pulse_width_us; null: the file's.
IsokineticResult run_isokinetic(const IsokineticConfig& config, const devices::IntensityDial* dial = nullptr);
IsotonicErgometerResult run_isotonic_ergometer(const IsotonicErgometerConfig& config,
                                               const devices::IntensityDial* dial = nullptr);

SessionDefinition ergometer_isokinetic_session();
SessionDefinition ergometer_isotonic_session();

}  // namespace fesctl::sessions
