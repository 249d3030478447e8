#pragma once
// Session files of the two training modes with the ergometer's built-in controller
// (thesis §5.6), declared once (config/option.hpp); docs/sessions.md's key tables are
// generated from them.
//   isokinetic (§5.6.1): m_upper at its maximum, m_lower at its most negative, the motor
//     holds the cadence; passive cycling first (the passive-torque table (5.28)), then
//     stimulation at the manual intensity (a constant pulse width here);
//   isotonic (§5.6.2): base cadence, resisting moment m_R = m_lower + M^_s (5.32), steps
//     of m_R while the rider is stimulated at the manual intensity.
// Stimulated muscles: the quadriceps and hamstrings as in Table 5.6, with the virtual
// subject's own intervals (Table 5.6's angles are in the thesis rig's crank convention).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/runtime/step_schedule.hpp"
#include "fesctl/sessions/common/step_list_codec.hpp"

namespace fesctl::sessions {

struct TrainingLoopSettings {
  double tick_ms = 5.0;
  int stimulation_every_ticks = 10;
  int onset_ramp_pulses = 2;
  double max_pulse_width_us = 500.0;
  double max_cadence_rpm = 90.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(tick_ms).above(0).at_most(50).in_unit("ms").doc(
        "loop tick = EKF step t_k (§5.5.3: 5 ms)"));
    a->Visit(FESCTL_NVP(stimulation_every_ticks)
                 .at_least(1)
                 .at_most(200)
                 .doc("pulses every n ticks (10: 20 Hz, Table 5.6)"));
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
                 .doc("an estimated cadence beyond this stops stimulation"));
  }
};

enum class TrainingPattern : std::uint8_t { subject, table_5_6 };

struct IsokineticConfig {
  std::string subject = "S1";
  std::uint64_t seed = 1;
  double cadence_rpm = 40.0;  ///< Fig. 5.21
  double passive_s = 35.0;    ///< passive cycling first (§5.6.1)
  double duration_s = 70.0;
  double pulse_width_us = 300.0;  ///< the manual intensity (dial), constant
  double settle_s = 5.0;          ///< after the stimulation starts, before the evaluation
  int lut_bins = 36;              ///< passive-torque table (5.28)
  /// "subject": the virtual subject's own intervals and currents; "table_5_6": the thesis'
  /// Table 5.6 intervals (table_5_6_pattern), the subject's currents.
  TrainingPattern pattern = TrainingPattern::subject;
  TrainingLoopSettings loop;

  void validate() const;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(subject).doc("virtual rider on the virtual motorised ergometer (S1, S2)"));
    a->Visit(
        FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc("seeds the rider's noise; same seed, same numbers"));
    a->Visit(FESCTL_NVP(cadence_rpm)
                 .above(5)
                 .at_most(80)
                 .in_unit("rpm")
                 .doc("the motor's cadence (Fig. 5.21: 40 rpm)"));
    a->Visit(FESCTL_NVP(passive_s).at_most(3600).above(0).in_unit("s").doc(
        "passive cycling first: the passive-torque table (5.28)"));
    a->Visit(FESCTL_NVP(duration_s)
                 .at_most(3600)
                 .above(0)
                 .in_unit("s")
                 .doc("whole test; above passive_s + settle_s"));
    a->Visit(FESCTL_NVP(pulse_width_us)
                 .at_most(1000)
                 .above(0)
                 .in_unit("us")
                 .doc("the manual intensity after the passive phase"));
    a->Visit(FESCTL_NVP(settle_s).at_most(3600).at_least(0).in_unit("s").doc(
        "after the stimulation starts, before the evaluation"));
    a->Visit(FESCTL_NVP(lut_bins).at_least(4).at_most(360).doc("bins of the passive-torque table"));
    a->Visit(FESCTL_NVP(pattern)
                 .one_of({{"subject", TrainingPattern::subject}, {"table_5_6", TrainingPattern::table_5_6}})
                 .doc("stimulation intervals: the subject's own, or thesis Table 5.6 (offset 0 deg, the "
                      "subject's currents)"));
    a->Visit(FESCTL_NVP(loop).doc("the 5 ms loop of §5.5.3"));
  }
};

struct IsotonicErgometerConfig {
  std::string subject = "S1";
  std::uint64_t seed = 1;
  double base_cadence_rpm = 20.0;       ///< omega_b (Fig. 5.22)
  double static_compensation_Nm = 3.0;  ///< M^_s of (5.32)
  double initial_cadence_rpm = 40.0;
  double pulse_width_us = 320.0;  ///< the manual intensity (S1: about 40 rpm at m_R = 1.7 N m)
  double duration_s = 80.0;
  /// m_R (5.32) in N m: 1.7 for the first 40 s, then 1 (Fig. 5.22); the motor's lower
  /// limit is m_R - M^_s.
  runtime::StepSchedule resisting_moment_Nm{1.7, {{40.0, 1.0}}};
  double settle_s = 10.0;  ///< cut after the start and after each step
  TrainingLoopSettings loop;

  void validate() const;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(subject).doc("virtual rider on the virtual motorised ergometer (S1, S2)"));
    a->Visit(
        FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc("seeds the rider's noise; same seed, same numbers"));
    a->Visit(FESCTL_NVP(base_cadence_rpm)
                 .at_least(0)
                 .at_most(40)
                 .in_unit("rpm")
                 .doc("omega_b: the motor's base cadence (Fig. 5.22: 20 rpm)"));
    a->Visit(FESCTL_NVP(static_compensation_Nm).at_least(0).at_most(20).in_unit("N m").doc("M^_s of (5.32)"));
    a->Visit(FESCTL_NVP(initial_cadence_rpm)
                 .at_least(0)
                 .at_most(80)
                 .in_unit("rpm")
                 .doc("the crank's speed at the start"));
    a->Visit(FESCTL_NVP(pulse_width_us).at_most(1000).above(0).in_unit("us").doc("the manual intensity"));
    a->Visit(FESCTL_NVP(duration_s).at_most(3600).above(0).in_unit("s").doc("length of the test"));
    double initial = resisting_moment_Nm.initial();
    std::vector<runtime::Step> steps = resisting_moment_Nm.steps();
    a->Visit(config::option("initial_resisting_moment_Nm", &initial)
                 .at_least(-20)
                 .at_most(20)
                 .in_unit("N m")
                 .doc("m_R = m_lower + M^_s (5.32) at the start"));
    a->Visit(config::option("resisting_moment_steps", &steps)
                 .in_unit("s, N m")
                 .doc("steps of m_R [time_s, moment_Nm] (Fig. 5.22: [40, 1.0]); times in increasing order "
                      "before duration_s"));
    resisting_moment_Nm = runtime::StepSchedule(initial, std::move(steps));
    a->Visit(FESCTL_NVP(settle_s).at_most(3600).at_least(0).in_unit("s").doc(
        "cut after the start and after each step before the means"));
    a->Visit(FESCTL_NVP(loop).doc("the 5 ms loop of §5.5.3"));
  }
};

IsokineticConfig load_isokinetic_config(const std::string& path);
IsotonicErgometerConfig load_isotonic_ergometer_config(const std::string& path);
IsokineticConfig parse_isokinetic_config(const std::string& toml_text, const std::string& source_name);
IsotonicErgometerConfig parse_isotonic_ergometer_config(const std::string& toml_text,
                                                        const std::string& source_name);
nlohmann::json isokinetic_config_to_json(const IsokineticConfig& config);
nlohmann::json isotonic_ergometer_config_to_json(const IsotonicErgometerConfig& config);
std::string isokinetic_config_keys_markdown();
std::string isotonic_ergometer_config_keys_markdown();

}  // namespace fesctl::sessions
