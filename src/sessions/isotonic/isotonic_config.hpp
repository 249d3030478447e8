#pragma once
// The configuration of the isotonic cadence-control session (seed 000 §3-4, thesis §6.3),
// read from a TOML file with strict validation: an unknown key, an impossible value or a
// missing subject is rejected -- naming the key -- before any device is touched.
//
// The keys are declared once, in the Serialize members below (config/option.hpp): unit,
// bounds and description drive the reader, the bounds check of a config built in code,
// the TOML and JSON writers (the "config" echoed in summary.json) and the key table of
// docs/sessions.md. validate() adds the checks that relate several keys (safety limits).
//
// Defaults are the seeds' values: 20 Hz stimulation (seed 000 §2.3), the stimulation
// subject's stimulation pattern (S1: thesis Table 6.1), rho = 0.1, t_obs = 1 s, t_rF = 2 s (seed 000 Table 2),
// S_d at the reference cadence 50 rpm (5.24 rad/s, seed 000 §4.2), R_d = Delta.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/runtime/safety_supervisor.hpp"
#include "fesctl/runtime/step_schedule.hpp"
#include "fesctl/sessions/common/model_acceptance.hpp"
#include "fesctl/sessions/common/step_list_codec.hpp"

namespace fesctl::sessions {

struct ChannelSetting {
  std::string muscle;       ///< e.g. "right_quadriceps"
  double start_deg = 0.0;   ///< static pattern interval [start, stop) in crank degrees
  double stop_deg = 0.0;    ///< may wrap through 360 (thesis Table 6.1: "270-0")
  double current_mA = 0.0;  ///< constant current (pulse width is the control input)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(muscle).required().doc("muscle group, e.g. \"right_quadriceps\""));
    a->Visit(FESCTL_NVP(start_deg).required().at_least(0).below(360).in_unit("deg")
                 .doc("static pattern interval [start, stop) in crank degrees"));
    a->Visit(FESCTL_NVP(stop_deg).required().at_least(0).below(360).in_unit("deg")
                 .doc("may wrap through 360 (thesis Table 6.1: 270-0); differs from start_deg"));
    a->Visit(FESCTL_NVP(current_mA)
                 .at_most(150)
                 .required()
                 .above(0)
                 .in_unit("mA")
                 .doc("constant current, at most safety.max_current_mA (pulse width is the control input)"));
  }
};

struct StimulationSettings {
  double frequency_Hz = 20.0;  ///< also the sample rate of identification and control
  double latency_ms = 150.0;   ///< activation/relaxation delay, pattern shift (4.4)
  /// Empty: the virtual subject's own pattern (S1: thesis Table 6.1); required with hardware.
  std::vector<ChannelSetting> channels;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(frequency_Hz)
                 .at_most(100)
                 .above(0)
                 .in_unit("Hz")
                 .doc("stimulation frequency = sample rate of identification and control; within the safety "
                      "limits"));
    a->Visit(FESCTL_NVP(latency_ms).at_least(0).at_most(500).in_unit("ms")
                 .doc("activation delay: rotation of your own channels' pattern (4.4)"));
    a->Visit(config::option("channel", &channels)
                 .doc("your own channels (required with hardware); none: the virtual subject's pattern"));
  }
};

struct PrbsSettings {
  double duration_s = 240.0;
  double mean_us = 300.0;       ///< PRBS mean pulse width ("close to the midrange")
  double amplitude_us = 50.0;   ///< +- around the mean
  int register_bits = 7;        ///< maximal-length sequence of 2^n - 1 bits
  int bit_samples = 40;         ///< samples per PRBS bit (2 s at 20 Hz, ~ the rise time)
  double resistance = 1.0;      ///< constant trainer resistance (factor of the nominal)
  double trim_start_s = 20.0;   ///< start-up transient cut before identification

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(duration_s).above(0).at_most(3600).in_unit("s").doc("length of Test PRBS (open loop)"));
    a->Visit(FESCTL_NVP(mean_us).at_least(0).at_most(1000).in_unit("us").doc(
        "PRBS mean pulse width; mean +- amplitude within [0, safety.max_pulse_width_us]"));
    a->Visit(FESCTL_NVP(amplitude_us).at_most(1000).above(0).in_unit("us").doc("+- around the mean"));
    a->Visit(FESCTL_NVP(register_bits).at_least(3).at_most(16).doc("maximal-length sequence of 2^n - 1 bits"));
    a->Visit(FESCTL_NVP(bit_samples)
                 .at_least(1)
                 .at_most(10000)
                 .in_unit("samples")
                 .doc("samples per PRBS bit (~ the rise time)"));
    a->Visit(FESCTL_NVP(resistance)
                 .at_most(100)
                 .at_least(0)
                 .doc("constant trainer resistance, factor of the nominal"));
    a->Visit(FESCTL_NVP(trim_start_s)
                 .at_least(0)
                 .at_most(3600)
                 .in_unit("s")
                 .doc("start-up transient cut before identification; below duration_s / 2"));
  }
};

struct IdentificationSettings {
  int max_den_order = 3;  ///< deg F = 1..max compared (seed 000 Bild 9)
  int num_coeffs = 1;     ///< coefficients of B (seed 000 Table 2: B = b_0)
  int max_delay = 10;     ///< nk searched by correlation in 1..max_delay
  /// The chosen model's simulation fit on the validation part (last 30 %) must reach this,
  /// or the session stops before design (model_acceptance.hpp).
  double min_fit_percent = kDefaultMinFitPercent;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(max_den_order).at_least(1).at_most(5).doc("deg F = 1..max compared (seed 000 Bild 9)"));
    a->Visit(FESCTL_NVP(num_coeffs).at_least(1).at_most(4).doc("coefficients of B (seed 000 Table 2: B = b_0)"));
    a->Visit(FESCTL_NVP(max_delay).at_least(1).at_most(40).in_unit("samples")
                 .doc("nk searched by correlation in 1..max_delay"));
    a->Visit(
        FESCTL_NVP(min_fit_percent)
            .at_least(0)
            .at_most(100)
            .in_unit("%")
            .doc("smallest accepted validation fit of the chosen model; below it, or when the estimator did "
                 "not converge, the session stops before design (exit 2)"));
  }
};

struct DesignSettings {
  double rho = 0.1;            ///< control weight of J = E{y^2 + rho u^2}
  double t_obs_s = 1.0;        ///< rise time of the observer polynomial C
  double t_rF_s = 2.0;         ///< rise time of the reference model A_m
  double sd_cadence_rpm = 50;  ///< S_d notch frequency (6.1): 50 rpm = 5.24 rad/s
  double min_gain_margin = 2.0;        ///< (2.x) gain margin, absolute (6 dB)
  double min_phase_margin_deg = 30.0;
  double max_sensitivity = 2.5;        ///< ||S||_inf upper bound (8 dB)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(rho).at_most(1e12).above(0).doc(
        "control weight of J = E{y^2 + rho u^2} (seed 000 Table 2)"));
    a->Visit(
        FESCTL_NVP(t_obs_s).above(0).at_most(600).in_unit("s").doc("rise time of the observer polynomial C"));
    a->Visit(
        FESCTL_NVP(t_rF_s).above(0).at_most(600).in_unit("s").doc("rise time of the reference model A_m"));
    a->Visit(FESCTL_NVP(sd_cadence_rpm)
                 .at_most(300)
                 .above(0)
                 .in_unit("rpm")
                 .doc("S_d notch (6.1) at this cadence; below the Nyquist frequency"));
    a->Visit(FESCTL_NVP(min_gain_margin)
                 .at_most(100)
                 .at_least(1)
                 .doc("smallest accepted gain margin, absolute (2 = 6 dB)"));
    a->Visit(FESCTL_NVP(min_phase_margin_deg).at_least(0).below(90).in_unit("deg")
                 .doc("smallest accepted phase margin"));
    a->Visit(
        FESCTL_NVP(max_sensitivity).at_most(100).at_least(1).doc("largest accepted ||S||_inf (2.5 = 8 dB)"));
  }
};

struct TrackingTest {   ///< Test CT: reference steps at constant resistance
  double duration_s = 90.0;
  double resistance = 1.0;
  runtime::StepSchedule reference_rpm{50.0, {{15.0, 60.0}, {35.0, 40.0}, {55.0, 60.0}, {75.0, 50.0}}};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(duration_s).above(0).at_most(3600).in_unit("s").doc("length of Test CT"));
    a->Visit(FESCTL_NVP(resistance)
                 .at_most(100)
                 .at_least(0)
                 .doc("constant trainer resistance, factor of the nominal"));
    // the schedule is one value in the program and two keys in the file
    double initial_rpm = reference_rpm.initial();
    std::vector<runtime::Step> steps = reference_rpm.steps();
    a->Visit(config::option("initial_rpm", &initial_rpm)
                 .at_least(0)
                 .at_most(300)
                 .in_unit("rpm")
                 .doc("reference before the first step; within the safety cadence range"));
    a->Visit(config::option("steps", &steps).in_unit("s, rpm")
                 .doc("reference steps [time_s, cadence_rpm] (Bild 10); times before duration_s"));
    reference_rpm = runtime::StepSchedule(initial_rpm, std::move(steps));
  }
};

struct RejectionTest {  ///< Test DR: constant reference, resistance steps
  double duration_s = 90.0;
  double reference_rpm = 50.0;
  runtime::StepSchedule resistance{1.0, {{20.0, 0.6}, {40.0, 1.0}, {60.0, 1.5}, {80.0, 1.0}}};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(duration_s).above(0).at_most(3600).in_unit("s").doc("length of Test DR"));
    a->Visit(FESCTL_NVP(reference_rpm)
                 .at_least(0)
                 .at_most(300)
                 .in_unit("rpm")
                 .doc("constant reference; within the safety cadence range"));
    double initial_resistance = resistance.initial();
    std::vector<runtime::Step> steps = resistance.steps();
    a->Visit(config::option("initial_resistance", &initial_resistance).at_least(0).at_most(1e6)
                 .doc("resistance factor before the first step"));
    a->Visit(config::option("steps", &steps).in_unit("s, factor")
                 .doc("resistance steps [time_s, factor] (Bild 11), factors in [0, 1e6]; times before duration_s"));
    resistance = runtime::StepSchedule(initial_resistance, std::move(steps));
  }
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
  /// The declared bounds (Serialize), then the checks relating several keys; throws
  /// std::invalid_argument naming the field and value.
  void validate() const;

  template <class Archive>
  void Serialize(Archive* a) {
    // not required() for the reader: a misspelt "subjekt" is reported as unknown first
    a->Visit(FESCTL_NVP(subject).doc("required: virtual subject preset with --devices sim (S1, S2) or the person"));
    a->Visit(FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc(
        "seeds the PRBS phase and the simulated noise; same seed, same numbers"));
    a->Visit(FESCTL_NVP(initial_cadence_rpm)
                 .at_least(0)
                 .at_most(300)
                 .in_unit("rpm")
                 .doc("the crank is brought up to speed before a test; within the safety cadence range"));
    a->Visit(FESCTL_NVP(spin_up_timeout_s).above(0).at_most(120).in_unit("s")
                 .doc("hardware: the longest the ergometer's motor may take to bring the crank up to speed"));
    // absent (no value) is held as +inf while the archive visits it
    double nominal = nominal_resistance.value_or(std::numeric_limits<double>::infinity());
    a->Visit(config::option("nominal_resistance", &nominal)
                 .above(0)
                 .at_most(1e6)
                 .unlimited_when_absent()
                 .default_from([] { return std::numeric_limits<double>::infinity(); },
                               "sim: the subject's nominal brake; hardware: 1")
                 .doc("trainer units per resistance factor 1.0 (the resistances of [prbs], [ct], [dr] are "
                      "factors)"));
    nominal_resistance = std::isinf(nominal) ? std::nullopt : std::optional<double>(nominal);
    a->Visit(FESCTL_NVP(compare_without_sd).doc("also run CT and DR with a controller designed without S_d"));
    a->Visit(FESCTL_NVP(stimulation).doc("stimulation frequency, latency and channels"));
    a->Table("safety", "limits checked before and during every test (runtime/safety_supervisor.hpp)", [&](auto& t) {
      t.Visit(config::option("max_pulse_width_us", &safety.max_pulse_width_us).above(0).at_most(1000).in_unit("us")
                  .doc("largest pulse width commanded (also the controller's u_max)"));
      t.Visit(config::option("max_current_mA", &safety.max_current_mA).above(0).at_most(150).in_unit("mA")
                  .doc("largest channel current"));
      t.Visit(config::option("min_frequency_Hz", &safety.min_frequency_Hz)
                  .at_most(100)
                  .above(0)
                  .in_unit("Hz")
                  .doc("lowest stimulation frequency"));
      t.Visit(config::option("max_frequency_Hz", &safety.max_frequency_Hz)
                  .at_least(0)
                  .at_most(100)
                  .in_unit("Hz")
                  .doc("highest stimulation frequency, at least min_frequency_Hz"));
      t.Visit(config::option("stale_timeout_s", &safety.stale_timeout_s)
                  .above(0)
                  .at_most(10)
                  .in_unit("s")
                  .doc("stop when no crank sample arrived for this long"));
      t.Visit(config::option("min_cadence_rpm", &safety.min_cadence_rpm)
                  .at_most(300)
                  .at_least(0)
                  .in_unit("rpm")
                  .doc("slower counts as a stalled crank"));
      t.Visit(config::option("max_cadence_rpm", &safety.max_cadence_rpm)
                  .at_least(0)
                  .at_most(300)
                  .in_unit("rpm")
                  .doc("overspeed; above min_cadence_rpm"));
      t.Visit(config::option("max_torque_Nm", &safety.max_torque_Nm)
                  .at_most(1000)
                  .above(0)
                  .in_unit("N m")
                  .doc("a crank torque beyond this (either direction) is a spasm: stimulation stops"));
    });
    a->Visit(FESCTL_NVP(prbs).doc("Test PRBS: open loop at constant resistance"));
    a->Visit(FESCTL_NVP(identification).doc("deg F = 1..max compared (Bild 9), nk by correlation"));
    a->Visit(FESCTL_NVP(design).doc("LQG design, seed 000 Table 2, and its acceptance margins"));
    a->Visit(FESCTL_NVP(ct).doc("Test CT: reference steps at constant resistance (Bild 10)"));
    a->Visit(FESCTL_NVP(dr).doc("Test DR: constant reference, resistance steps (Bild 11)"));
  }
};

/// Thesis Table 6.1 (subject S1): six muscle groups, intervals in degrees, currents.
std::vector<ChannelSetting> table_6_1_channels();

/// Parses and validates; errors name "<source>:<line>: <key> = <value>: <why>".
IsotonicConfig parse_isotonic_config(const std::string& toml_text, const std::string& source_name);
IsotonicConfig load_isotonic_config(const std::string& path);
/// TOML text that parse_isotonic_config() reads back into the same configuration.
std::string format_isotonic_config(const IsotonicConfig& config);
/// The same keys as a JSON object: the effective configuration echoed in summary.json.
nlohmann::json isotonic_config_to_json(const IsotonicConfig& config);
/// Markdown table of every key of an isotonic session file (docs/sessions.md).
std::string isotonic_config_keys_markdown();

}  // namespace fesctl::sessions
