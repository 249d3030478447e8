#pragma once
// Stimulation patterns in readable TOML files (angles in degrees, times in ms):
//
//   decision_period_ms = 50          # 50 ms on the trike, 5 ms on the ergometer
//   stimulation_period_decisions = 1
//   onset_ramp_pulses = 0
//   inhibit_reactivation = true
//   [[channel]]
//   name = "right_quadriceps"        # muscle and side are taken from the name unless given
//   channel = 0
//   start_deg = 55
//   stop_deg = 155
//   current_mA = 90
//   latency_ms = 150
//   max_pulse_width_us = 500         # optional limits: max_current_mA, max_frequency_Hz
//
// A subject file holds the same keys in its [pattern] table.
#include <string>

#include "stim/stimulation_pattern.hpp"
#include "stim/toml_reader.hpp"

namespace fesctl::stim {

/// Reads the pattern keys of `table` (context names it in errors); validates.
PatternSettings read_pattern(const toml::table& table, const std::string& context);
/// Loads and validates a pattern file; errors name the file and key.
PatternSettings load_pattern_file(const std::string& path);
/// TOML text that read_pattern() turns back into the same settings (degrees rounded to
/// 1e-9), without a table header: usable as a file or below a [pattern] header.
std::string format_pattern(const PatternSettings& settings, const std::string& table_prefix = "");

/// The muscle group and side named by e.g. "left_gluteus" (false when it names neither).
bool muscle_from_name(const std::string& name, MuscleGroup& group, Side& side);

}  // namespace fesctl::stim
