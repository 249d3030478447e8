#pragma once
// Evaluation of the closed-loop tests of the isotonic session (seed 000 §4.2, thesis
// §6.3.4) into the numbers of summary.json; the metric definitions are in
// isotonic_metrics.hpp.
#include <nlohmann/json.hpp>

#include "fesctl/sessions/isotonic_config.hpp"
#include "fesctl/sessions/isotonic_test_record.hpp"

namespace fesctl::sessions {

/// Samples at the start of a test left out of error statistics (the controller starting).
inline constexpr double kStartupSkip_s = 2.0;

/// Test CT: rise_time_s (mean over the steps; 10-90 % from the cadence of the last second
/// before the step to the new reference), rise_times_s, rms_error_rpm (raw and with
/// the ripple averaged out), steady_state_error_rpm (largest |mean r - v| over the last 3 s
/// of each reference level), pulse_width_range_us, per-segment means, stop reason.
nlohmann::json evaluate_tracking(const TestRecord& ct, const IsotonicConfig& config);

/// Test DR: max_deviation_rpm (largest |r - v| with the ripple averaged out), per-step
/// deviations, rms_error_rpm, steady_state_error_rpm, pulse_width_range_us, segments.
nlohmann::json evaluate_rejection(const TestRecord& dr, const IsotonicConfig& config);

/// Ripple at the cadence frequency in Test DR from 5 s to the first resistance step:
/// amplitudes of the first (and second) crank harmonic of cadence and pulse width.
nlohmann::json evaluate_ripple(const TestRecord& dr, const IsotonicConfig& config);

/// Stop reason, every stop event, clamps and timing of a test.
nlohmann::json loop_summary(const TestRecord& rec);

/// The ripple-free cadence used for rise times and deviations: the first two crank-angle
/// harmonics removed (remove_crank_ripple, window one revolution at cadence_rpm).
std::vector<double> smoothed_cadence(const TestRecord& rec, double cadence_rpm, double Ts_s);

}  // namespace fesctl::sessions
