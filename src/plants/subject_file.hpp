#pragma once
// Virtual subjects in readable TOML files (examples/subjects/S1.toml, S2.toml). Keys are
// the field names of CyclistParameters / MuscleParameters (units in the names), grouped
// in tables; the stimulation pattern is the [pattern] table in the format of
// stim/pattern_file.hpp. Every key is optional (defaults of CyclistParameters); unknown
// keys are rejected with the table and key named.
//
//   name = "S1"
//   nominal_pulse_width_us = 300.0
//   [geometry]   thigh_m, shank_m, crank_m, hip_crank_m, hip_crank_slope_deg
//   [legs]       thigh_mass_kg, shank_mass_kg, *_com_fraction, *_gyration_fraction
//   [trainer]    crank_inertia_kgm2, static_friction_Nm, static_friction_smoothing_rad_s,
//                viscous_friction_Nms, nominal_resistance_Nms
//   [noise]      torque_noise_Nm, torque_noise_time_constant_s
//   [sensor]     encoder_bits, sensor_period_s, cadence_window_s, cadence_filter_time_constant_s
//   [simulation] integration_step_s, pulse_hold_s
//   [[muscle]]   name, group, side, channel, max_torque_Nm, ... (MuscleParameters)
//   [pattern]    decision_period_ms, ..., [[pattern.channel]] ...
#include <string>

#include "fesctl/plants/cyclist_parameters.hpp"

namespace fesctl::plants {

/// Reads and validates a subject file; errors name the file, table and key.
VirtualSubject load_subject_file(const std::string& path);
/// A preset name ("S1", "S2") or the path of a subject file.
VirtualSubject load_subject(const std::string& preset_name_or_path);
/// Parses subject TOML text (source names it in errors).
VirtualSubject parse_subject(const std::string& toml_text, const std::string& source);
/// TOML text that load/parse turn back into the same subject (numbers to 12 digits).
std::string format_subject(const VirtualSubject& subject);

}  // namespace fesctl::plants
