#pragma once
// Evaluation of the closed-loop trials of the isotonic session (seed 000 §4.2, thesis
// §6.3.4) into typed results, each serialised once by its to_json (the summary.json keys
// of docs/sessions.md); the metric definitions are in model/signal_metrics.hpp.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/common/trial_record.hpp"
#include "fesctl/sessions/isotonic/isotonic_config.hpp"

namespace fesctl::sessions {

/// Samples at the start of a trial left out of error statistics (the controller starting).
inline constexpr double kStartupSkip_s = 2.0;

/// How a trial ended: stop reason, every stop event, clamps, ticks.
struct TrialOutcome {
  bool completed = false;
  std::string stop_reason;  ///< runtime::to_string(StopReason), "end_of_test" when completed
  double stop_time_s = 0.0;
  struct Event {
    double t_s = 0.0;
    std::string reason;
    double value = 0.0;
    std::string detail;  ///< what the device said (a stimulator fault), "" otherwise
  };
  std::vector<Event> stop_events;
  long pulse_width_clamps = 0;
  std::int64_t ticks = 0;
  double duration_s = 0.0;
  void add_to(nlohmann::json& j) const;
  nlohmann::json to_json() const;
};
TrialOutcome trial_outcome(const TrialRecord& rec);

/// Per constant segment of a schedule: the means and the steady-state error.
struct SegmentStatistics {
  double t_start_s = 0.0, t_end_s = 0.0;
  double value = 0.0;  ///< the schedule's value (reference rpm or resistance factor)
  double mean_pulse_width_us = 0.0;
  double mean_cadence_rpm = 0.0;
  double steady_state_error_rpm = 0.0;  ///< mean r - v over the last 3 s (NaN if empty)
  nlohmann::json to_json(const char* value_name) const;
};

/// Test CT (reference steps).
struct TrackingEvaluation {
  TrialOutcome outcome;
  struct StepRise {
    double t_s = 0.0, from_reference_rpm = 0.0, from_cadence_rpm = 0.0, to_rpm = 0.0, rise_time_s = 0.0;
  };
  std::vector<StepRise> steps;
  std::vector<double> rise_times_s;  ///< the finite ones
  double rise_time_s = 0.0;          ///< their mean (NaN if none)
  double rms_error_rpm = 0.0, rms_error_smoothed_rpm = 0.0;
  std::vector<SegmentStatistics> segments;  ///< value = reference_rpm
  double steady_state_error_rpm = 0.0;      ///< largest |segment steady-state error|
  std::pair<double, double> pulse_width_range_us{0.0, 0.0};
  /// Fatigue: the mean pulse width at the same reference early and late in the trial.
  struct SameReference {
    double reference_rpm = 0.0, first_mean_pulse_width_us = 0.0, last_mean_pulse_width_us = 0.0, rise_us = 0.0;
  };
  std::vector<SameReference> pulse_width_at_same_reference;
  nlohmann::json to_json() const;
};

/// Test DR (resistance steps at a constant reference).
struct RejectionEvaluation {
  TrialOutcome outcome;
  double max_deviation_rpm = 0.0;  ///< largest |r - v| with the ripple removed
  struct StepDeviation {
    double t_s = 0.0, from_resistance = 0.0, to_resistance = 0.0, max_deviation_rpm = 0.0, signed_deviation_rpm = 0.0;
  };
  std::vector<StepDeviation> steps;
  double rms_error_rpm = 0.0, rms_error_smoothed_rpm = 0.0;
  std::vector<SegmentStatistics> segments;  ///< value = resistance_factor
  double steady_state_error_rpm = 0.0;
  std::pair<double, double> pulse_width_range_us{0.0, 0.0};
  /// Fatigue: the mean pulse width at the initial resistance, first and last segment.
  double first_pulse_width_at_initial_resistance_us = 0.0, last_pulse_width_at_initial_resistance_us = 0.0;
  nlohmann::json to_json() const;
};

/// Ripple at the cadence frequency in Test DR from 5 s to the first resistance step.
struct RippleEvaluation {
  std::pair<double, double> window_s{0.0, 0.0};
  double cadence_rpm = 0.0;     ///< first crank harmonic (NaN when the window is too short)
  double pulse_width_us = 0.0;
  struct Harmonic {
    double cadence_rpm = 0.0, pulse_width_us = 0.0;
  };
  std::optional<Harmonic> second_harmonic;  ///< absent when the window is too short
  nlohmann::json to_json() const;
};

TrackingEvaluation evaluate_tracking(const TrialRecord& ct, const IsotonicConfig& config);
RejectionEvaluation evaluate_rejection(const TrialRecord& dr, const IsotonicConfig& config);
RippleEvaluation evaluate_ripple(const TrialRecord& dr, const IsotonicConfig& config);

/// The ripple-free cadence used for rise times and deviations: the first two crank-angle
/// harmonics removed (model::remove_angle_harmonics, window one revolution at cadence_rpm).
std::vector<double> smoothed_cadence(const TrialRecord& rec, double cadence_rpm, double Ts_s);

}  // namespace fesctl::sessions
