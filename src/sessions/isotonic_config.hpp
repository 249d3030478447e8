#pragma once
// The configuration of the isotonic cadence-control session (seed 000 §3-4, thesis §6.3),
// read from a TOML file with strict validation: an unknown key, an impossible value or a
// missing subject is rejected -- naming the key -- before any device is touched.
//
// Defaults are the seeds' values: 20 Hz stimulation (seed 000 §2.3), the stimulation
// subject's stimulation pattern (S1: thesis Table 6.1), rho = 0.1, t_obs = 1 s, t_rF = 2 s (seed 000 Table 2),
// S_d at the reference cadence 50 rpm (5.24 rad/s, seed 000 §4.2), R_d = Delta.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fesctl/runtime/safety_supervisor.hpp"
#include "fesctl/runtime/step_schedule.hpp"

namespace fesctl::sessions {

struct ChannelSetting {
  std::string muscle;       ///< e.g. "right_quadriceps"
  double start_deg = 0.0;   ///< static pattern interval [start, stop) in crank degrees
  double stop_deg = 0.0;    ///< may wrap through 360 (thesis Table 6.1: "270-0")
  double current_mA = 0.0;  ///< constant current (pulse width is the control input)
};

struct StimulationSettings {
  double frequency_Hz = 20.0;  ///< also the sample rate of identification and control
  double latency_ms = 150.0;   ///< activation/relaxation delay, pattern shift (4.4)
  /// Empty: the virtual subject's own pattern (S1: thesis Table 6.1); required with hardware.
  std::vector<ChannelSetting> channels;
};

struct PrbsSettings {
  double duration_s = 240.0;
  double mean_us = 300.0;       ///< PRBS mean pulse width ("close to the midrange")
  double amplitude_us = 50.0;   ///< +- around the mean
  int register_bits = 7;        ///< maximal-length sequence of 2^n - 1 bits
  int bit_samples = 40;         ///< samples per PRBS bit (2 s at 20 Hz, ~ the rise time)
  double resistance = 1.0;      ///< constant trainer resistance (factor of the nominal)
  double trim_start_s = 20.0;   ///< start-up transient cut before identification
};

struct IdentificationSettings {
  int max_den_order = 3;  ///< deg F = 1..max compared (seed 000 Bild 9)
  int num_coeffs = 1;     ///< coefficients of B (seed 000 Table 2: B = b_0)
  int max_delay = 10;     ///< nk searched by correlation in 1..max_delay
};

struct DesignSettings {
  double rho = 0.1;            ///< control weight of J = E{y^2 + rho u^2}
  double t_obs_s = 1.0;        ///< rise time of the observer polynomial C
  double t_rF_s = 2.0;         ///< rise time of the reference model A_m
  double sd_cadence_rpm = 50;  ///< S_d notch frequency (6.1): 50 rpm = 5.24 rad/s
  double min_gain_margin = 2.0;        ///< (2.x) gain margin, absolute (6 dB)
  double min_phase_margin_deg = 30.0;
  double max_sensitivity = 2.5;        ///< ||S||_inf upper bound (8 dB)
};

struct TrackingTest {   ///< Test CT: reference steps at constant resistance
  double duration_s = 90.0;
  double resistance = 1.0;
  runtime::StepSchedule reference_rpm{50.0, {{15.0, 60.0}, {35.0, 40.0}, {55.0, 60.0}, {75.0, 50.0}}};
};

struct RejectionTest {  ///< Test DR: constant reference, resistance steps
  double duration_s = 90.0;
  double reference_rpm = 50.0;
  runtime::StepSchedule resistance{1.0, {{20.0, 0.6}, {40.0, 1.0}, {60.0, 1.5}, {80.0, 1.0}}};
};

struct IsotonicConfig {
  std::string subject;         ///< required: virtual subject preset ("S1", "S2") or the person
  std::uint64_t seed = 1;      ///< seeds the PRBS phase and the simulated noise
  double initial_cadence_rpm = 50.0;  ///< the crank is brought up to speed before a test
  /// Hardware: the longest the ergometer's motor may take to bring the crank up to speed
  /// (IsotonicRig::spin_up); the test then starts anyway and the supervisor decides.
  double spin_up_timeout_s = 15.0;
  /// Trainer units per resistance factor 1.0 (the resistances in [prbs], [ct], [dr] are
  /// factors of it). Default: the virtual subject's nominal brake (N m s/rad); 1.0 with
  /// hardware (the factors are then device levels).
  std::optional<double> nominal_resistance;
  StimulationSettings stimulation;
  runtime::SafetyLimits safety;
  PrbsSettings prbs;
  IdentificationSettings identification;
  DesignSettings design;
  TrackingTest ct;
  RejectionTest dr;
  bool compare_without_sd = true;  ///< also run CT and DR with a controller without S_d

  double Ts_s() const { return 1.0 / stimulation.frequency_Hz; }
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// Thesis Table 6.1 (subject S1): six muscle groups, intervals in degrees, currents.
std::vector<ChannelSetting> table_6_1_channels();

/// Parses and validates; errors name "<source>:<line>: <key> = <value>: <why>".
IsotonicConfig parse_isotonic_config(const std::string& toml_text, const std::string& source_name);
IsotonicConfig load_isotonic_config(const std::string& path);

}  // namespace fesctl::sessions
