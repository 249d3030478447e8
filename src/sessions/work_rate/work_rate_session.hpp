#pragma once
// Work-rate control on the virtual motorised ergometer (thesis ch. 6):
//   isokinetic (§6.4): the customised motor cadence controller (§5.7) holds omega_r; the
//     rider's active torque m^_A = -m^_M - LUT(phi^) (5.29), averaged over each revolution
//     (6.4) and sampled at 0 deg (6.5), is controlled by the pulse width (held per revolution)
//     with the self-tuning controller of control/self_tuning_torque.hpp; the work rate is
//     W = omega m_A (6.2), the torque reference m_Ar = W_r / omega_r (6.3) with omega_r in
//     rad/s (the thesis' T_s^omega = 1/omega_r uses rev/s).
//     Test P: one minute passive, the passive-torque table (5.28).
//     Test T: a pulse-width staircase, the threshold u_thr where the averaged torque first
//       rises and the static curve (Fig. 6.6).
//     Test WRT: work-rate steps 0 <-> W (Fig. 6.7) for each forgetting factor.
//   isotonic (§6.2): the device's isotonic mode with the resistance m_R = W_r / omega_r; the
//     rider's work rate at the smallest resistance (the unbraked system) is the least this
//     strategy reaches.
// Results are typed and serialised once (to_json).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/common/ergometer_rig.hpp"
#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/work_rate/work_rate_config.hpp"

namespace fesctl::sessions {

/// One row per crank revolution (the controller's sample).
struct RevolutionTrace {
  std::vector<double> t_s, reference_W, reference_model_W, work_rate_W, work_rate_true_W, torque_Nm,
      torque_true_Nm, pulse_width_us, gain_estimate_Nm_per_us, cadence_rpm;
  std::vector<int> trusted;
  std::size_t size() const { return t_s.size(); }
};

struct WorkRateTestPResult {
  std::vector<double> passive_torque_Nm;  ///< the table (5.28), one value per bin
  double passive_torque_mean_Nm = 0.0;    ///< mean over the turn
  double passive_power_W = 0.0;           ///< omega_r x mean: what turning the legs costs
  nlohmann::json to_json() const;
};

struct WorkRateTestTResult {
  /// Zero of the straight line (6.6) through the static curve's points above rise_torque_Nm.
  double threshold_us = 0.0;
  double threshold_us_true = 0.0;  ///< min over the stimulated muscles of threshold charge / current
  bool found = false;
  double static_gain_Nm_per_us = 0.0;                       ///< the slope of that line
  std::vector<double> step_pulse_width_us, step_torque_Nm;  ///< the static curve (Fig. 6.6 circles)
  RevolutionTrace revolutions;
  nlohmann::json to_json() const;  ///< the keys docs/work-rate.md lists
  nlohmann::json details_to_json() const;
};

struct WorkRateWrtResult {
  double forgetting_factor = 0.0;
  std::optional<double> gain_estimate_settled_s;  ///< b^ within 10 % of its final value from here on
  double tracking_rms_error_W = 0.0;              ///< after settling, against H_r-filtered reference
  double pulse_width_min_us = 0.0, pulse_width_max_us = 0.0;  ///< while stimulating
  double min_work_rate_W = 0.0;  ///< smallest revolution-mean rider power (true), after settling
  /// Mean rider power (true) over the revolutions of a 0 W plateau (after settling, after a
  /// step down) with the stimulation off; the plateau largest in magnitude. NaN: never off.
  double zero_plateau_work_rate_W = 0.0;
  double time_to_off_s = 0.0;  ///< longest time from a step to 0 W until the stimulation is off
  double zero_plateau_work_rate_estimated_W = 0.0;  ///< the same from the torque estimate (5.29)
  std::size_t off_revolutions = 0;                  ///< revolutions with the stimulation off (W_r = 0)
  double final_gain_Nm_per_us = 0.0;
  double pulse_width_first_high_us = 0.0;  ///< mean pulse width, last 5 revolutions of the first W plateau
  double pulse_width_last_high_us = 0.0;   ///< same, the last W plateau (after fatigue)
  double work_rate_first_high_W = 0.0, work_rate_last_high_W = 0.0;
  double max_pulse_width_change_us = 0.0;  ///< largest change between two stimulated revolutions
  std::size_t redesigns = 0, held_designs = 0;
  bool completed = false;
  std::string stop_reason;
  RevolutionTrace revolutions;
  ErgometerTrace trace;
  nlohmann::json to_json() const;  ///< the keys docs/work-rate.md lists
  nlohmann::json details_to_json() const;
};

struct WorkRateIsotonicResult {
  double min_work_rate_W = 0.0;  ///< rider's mean power at the smallest resistance (true)
  double min_work_rate_estimated_W = 0.0;
  double brake_power_W = 0.0;     ///< m_R omega at 0 W desired
  double mean_cadence_rpm = 0.0;  ///< at 0 W desired
  double pulse_width_us = 0.0;    ///< that held the cadence at 0 W desired
  bool completed = false;
  std::string stop_reason;
  ErgometerTrace trace;
  nlohmann::json to_json() const;
};

struct WorkRateResult {
  SessionHeader header{"work-rate", "session work-rate"};
  nlohmann::json config;
  WorkRateTestPResult test_p;
  WorkRateTestTResult test_t;
  std::vector<WorkRateWrtResult> test_wrt;  ///< one per forgetting factor
  std::optional<WorkRateIsotonicResult> isotonic;
  nlohmann::json loop_timing;
  nlohmann::json to_json() const;
};

/// Time from which b^ stays within `fraction` of its last value (nullopt: never).
std::optional<double> settled_time(const std::vector<double>& t_s, const std::vector<double>& values,
                                   double fraction);

/// Runs the whole session (Tests P, T, WRT, isotonic); throws std::invalid_argument for bad input.
WorkRateResult run_work_rate(const WorkRateConfig& config);

/// Figs. 6.6-6.7 (svg via gnuplot when installed) and report.html; returns the report's path.
std::string write_work_rate_report(const WorkRateResult& result, const std::string& out_dir, bool plots);

SessionDefinition work_rate_session();

}  // namespace fesctl::sessions
