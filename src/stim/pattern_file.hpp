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
#include <initializer_list>
#include <string>

#include "fesctl/stim/stimulation_pattern.hpp"
#include "fesctl/config/toml_reader.hpp"

namespace fesctl::stim {

/// Reads the pattern keys of the table under `reader` (rejecting unknown ones) and
/// validates; errors name the file and the full key ("pattern.channel[2].start_deg").
PatternSettings read_pattern(config::TomlReader& reader);
/// Parses pattern TOML text; source names it in errors.
PatternSettings parse_pattern(const std::string& toml_text, const std::string& source);
/// Loads and validates a pattern file; errors name the file and key.
PatternSettings load_pattern_file(const std::string& path);
/// TOML text that read_pattern() turns back into the same settings (degrees rounded to
/// 1e-9), without a table header: usable as a file or below a [pattern] header.
std::string format_pattern(const PatternSettings& settings, const std::string& table_prefix = "");

/// The names parse_muscle_group() and parse_side() accept, for TomlReader::choice().
inline constexpr std::initializer_list<const char*> kMuscleGroupNames = {"quadriceps", "hamstrings", "gluteus", "other"};
inline constexpr std::initializer_list<const char*> kSideNames = {"right", "left"};

/// The muscle group and side named by e.g. "left_gluteus" (false when it names neither).
bool muscle_from_name(const std::string& name, MuscleGroup& group, Side& side);

}  // namespace fesctl::stim
