#pragma once
// The session file of the customised motor cadence controller (thesis §5.7), read with
// strict validation before anything moves: an unknown key or an impossible value is
// rejected naming the key. The keys are declared once, in the Serialize members below
// (config/option.hpp); docs/sessions.md's key table is generated from them.
//
// Defaults are the thesis' values: Test PRBS of 2000 samples held >= 50 samples each,
// 40 +- 10 % duty cycle, the first second cut (§5.7.2-5.7.3); ARMAX of first order with
// nk = 3; the design file examples/design/motor_cadence_repetitive.toml (t_r 0.10/0.08 s,
// k_r = 0.2) with N from (5.33); Test C at 40 rpm with the quadriceps only, the pulse width
// raised part-way (§5.7.3).
#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"

namespace fesctl::sessions {

struct MotorPrbsSettings {
  int samples = 2000;     ///< one period of the sequence, at the controller's 20 ms
  int hold_samples = 50;  ///< each level held at least this long
  double mean_percent = 40.0;
  double amplitude_percent = 10.0;
  double trim_start_s = 1.0;  ///< cut before identification (§5.7.3)
  double initial_cadence_rpm = 40.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(samples).at_least(100).at_most(100000).in_unit("samples").doc(
        "length of Test PRBS at the controller's sample time (thesis: 2000)"));
    a->Visit(FESCTL_NVP(hold_samples)
                 .at_most(100000)
                 .at_least(1)
                 .in_unit("samples")
                 .doc("each level held at least this long (thesis: 50)"));
    a->Visit(FESCTL_NVP(mean_percent)
                 .at_least(-100)
                 .at_most(100)
                 .in_unit("%")
                 .doc("mean duty cycle; mean +- amplitude within [-100, 100]"));
    a->Visit(FESCTL_NVP(amplitude_percent).above(0).at_most(100).in_unit("%").doc("+- around the mean"));
    a->Visit(FESCTL_NVP(trim_start_s)
                 .at_most(3600)
                 .at_least(0)
                 .in_unit("s")
                 .doc("cut before identification (thesis: 1 s)"));
    a->Visit(FESCTL_NVP(initial_cadence_rpm)
                 .at_least(0)
                 .at_most(80)
                 .in_unit("rpm")
                 .doc("the crank's speed at the start"));
  }
};

struct MotorIdentificationSettings {
  int na = 1;  ///< degrees of A, B, C (thesis: first order, no zeros)
  int nb = 0;
  int nc = 1;
  int nk = 3;  ///< the three-sample delay of the serial link

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(na).at_least(1).at_most(4).doc("degree of A of the ARMAX model"));
    a->Visit(FESCTL_NVP(nb).at_least(0).at_most(3).doc("degree of B (0: one coefficient b_0)"));
    a->Visit(FESCTL_NVP(nc).at_least(0).at_most(4).doc("degree of C"));
    a->Visit(FESCTL_NVP(nk).at_least(1).at_most(10).in_unit("samples").doc("input delay (thesis: 3)"));
  }
};

struct MotorTestC {
  double duration_s = 100.0;
  double reference_rpm = 40.0;
  double stimulation_start_s = 5.0;  ///< the quadriceps are stimulated from here
  double repetitive_on_s = 30.0;     ///< the plug-in is switched on here
  double pulse_width_us = 300.0;
  double raise_at_s = 70.0;  ///< the pulse width is raised here (thesis: 70 s)
  double raised_pulse_width_us = 360.0;
  double window_s = 10.0;  ///< the variations are peak to peak over this window

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(duration_s)
                 .at_most(3600)
                 .above(0)
                 .in_unit("s")
                 .doc("length of Test C (and of the built-in comparison)"));
    a->Visit(FESCTL_NVP(reference_rpm)
                 .above(5)
                 .at_most(80)
                 .in_unit("rpm")
                 .doc("constant reference; N from (5.33)"));
    a->Visit(FESCTL_NVP(stimulation_start_s)
                 .at_most(3600)
                 .at_least(0)
                 .in_unit("s")
                 .doc("quadriceps stimulated from here"));
    a->Visit(FESCTL_NVP(repetitive_on_s)
                 .at_most(3600)
                 .at_least(0)
                 .in_unit("s")
                 .doc("the plug-in is switched on here; at least window_s after stimulation_start_s"));
    a->Visit(FESCTL_NVP(pulse_width_us)
                 .at_most(1000)
                 .above(0)
                 .in_unit("us")
                 .doc("pulse width until raise_at_s; within the channel limits"));
    a->Visit(FESCTL_NVP(raise_at_s)
                 .at_most(3600)
                 .at_least(0)
                 .in_unit("s")
                 .doc("the pulse width is raised here; after repetitive_on_s, before duration_s"));
    a->Visit(FESCTL_NVP(raised_pulse_width_us)
                 .at_most(1000)
                 .above(0)
                 .in_unit("us")
                 .doc("pulse width from raise_at_s"));
    a->Visit(FESCTL_NVP(window_s).at_most(3600).above(0).in_unit("s").doc(
        "the cadence variations are peak to peak over the window_s before each change"));
  }
};

/// Test D: the plug-in on from the start at test_c.reference_rpm, the reference changed to
/// changed_reference_rpm part-way; the plug-in is redesigned for the new N of (5.33) in the
/// loop (the delays only, control::repetitive_rst_law_for_period) and swapped in bumplessly.
struct MotorTestD {
  double duration_s = 80.0;  ///< 0: no Test D
  double change_at_s = 40.0;
  double changed_reference_rpm = 50.0;
  double lowest_reference_rpm = 20.0;  ///< sizes the delay line: N of (5.33) at this cadence

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(duration_s)
                 .at_least(0)
                 .at_most(3600)
                 .in_unit("s")
                 .doc("length of Test D (0: none); test_c's stimulation, pulse width and window"));
    a->Visit(FESCTL_NVP(change_at_s)
                 .at_least(0)
                 .at_most(3600)
                 .in_unit("s")
                 .doc("the reference changes here; at least test_c.window_s after test_c.stimulation_start_s "
                      "and before duration_s"));
    a->Visit(FESCTL_NVP(changed_reference_rpm)
                 .above(5)
                 .at_most(80)
                 .in_unit("rpm")
                 .doc("the reference from change_at_s; the plug-in is redesigned for its N (5.33)"));
    a->Visit(FESCTL_NVP(lowest_reference_rpm)
                 .above(5)
                 .at_most(80)
                 .in_unit("rpm")
                 .doc("the controller's delay line is sized for N (5.33) at this cadence; at most both "
                      "references"));
  }
};

struct MotorLoopSettings {
  double tick_ms = 5.0;
  int controller_every_ticks = 4;
  int stimulation_every_ticks = 10;
  int onset_ramp_pulses = 2;
  double max_pulse_width_us = 500.0;
  double max_cadence_rpm = 90.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(tick_ms).above(0).at_most(50).in_unit("ms").doc(
        "loop tick = EKF step t_k (§5.5.3: 5 ms)"));
    a->Visit(FESCTL_NVP(controller_every_ticks)
                 .at_least(1)
                 .at_most(100)
                 .doc("motor controller every n ticks (4: 20 ms, the identified model's sample time)"));
    a->Visit(
        FESCTL_NVP(stimulation_every_ticks).at_least(1).at_most(200).doc("pulses every n ticks (10: 20 Hz)"));
    a->Visit(FESCTL_NVP(onset_ramp_pulses)
                 .at_least(0)
                 .at_most(20)
                 .doc("pulse-width ramp at each activation onset (§5.5.2)"));
    a->Visit(
        FESCTL_NVP(max_pulse_width_us).above(0).at_most(1000).in_unit("us").doc("largest pulse width sent"));
    a->Visit(FESCTL_NVP(max_cadence_rpm)
                 .above(0)
                 .at_most(200)
                 .in_unit("rpm")
                 .doc("an estimated cadence beyond this stops stimulation and motor"));
  }
};

struct MotorCadenceConfig {
  std::string subject = "S1";
  std::uint64_t seed = 1;
  /// The design problem (its plant is replaced by the identified model, its period by
  /// (5.33)); relative to the session file's folder.
  std::string design_file = "design/motor_cadence_repetitive.toml";
  bool compare_builtin = true;
  MotorPrbsSettings prbs;
  MotorIdentificationSettings identification;
  MotorTestC test_c;
  MotorTestD test_d;
  MotorLoopSettings loop;
  std::string source_dir = ".";  ///< not a key: the session file's folder

  double controller_Ts_s() const { return 1e-3 * loop.tick_ms * loop.controller_every_ticks; }
  /// The declared bounds, then the checks relating several keys; throws
  /// std::invalid_argument naming the key and value.
  void validate() const;
  /// The design file's path as the session opens it.
  std::string design_path() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(subject).doc("virtual rider on the virtual motorised ergometer (S1, S2)"));
    a->Visit(FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc(
        "seeds the PRBS phase and the rider's noise; same seed, same numbers"));
    a->Visit(FESCTL_NVP(design_file)
                 .doc("design problem (pole placement + plug-in); relative to this file's folder"));
    a->Visit(FESCTL_NVP(compare_builtin).doc("also run Test C's disturbance under the built-in controller"));
    a->Visit(FESCTL_NVP(prbs).doc("Test PRBS on the duty cycle, no stimulation"));
    a->Visit(FESCTL_NVP(identification).doc("ARMAX orders of the duty-cycle -> cadence model"));
    a->Visit(FESCTL_NVP(test_c).doc(
        "Test C: constant reference, quadriceps stimulation, plug-in switched on part-way"));
    a->Visit(FESCTL_NVP(test_d).doc(
        "Test D: plug-in on, the reference cadence changed part-way, the plug-in redesigned for the new N"));
    a->Visit(FESCTL_NVP(loop).doc("the 5 ms loop of §5.5.3"));
  }
};

MotorCadenceConfig parse_motor_cadence_config(const std::string& toml_text, const std::string& source_name);
MotorCadenceConfig load_motor_cadence_config(const std::string& path);
nlohmann::json motor_cadence_config_to_json(const MotorCadenceConfig& config);
/// Markdown table of every key (docs/sessions.md).
std::string motor_cadence_config_keys_markdown();

}  // namespace fesctl::sessions
