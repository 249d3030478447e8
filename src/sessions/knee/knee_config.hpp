#pragma once
// Configuration of the knee-angle session (Schauer & Hunt, IFAC 2000, seed 003), read from a
// TOML file with strict validation (unknown keys and impossible values are rejected by name).
// Defaults are the seed's where it gives them: the ramp 0-500 us, Theta^s = 0.7, a 40 s PRBS,
// ARX na = 2, nb = 0, nk = 2, and Table 1's design parameters of C1-C3 (C3: k_p = 0.5 and the
// upper pulse-width limit 250 us of Fig. 7).
//
// The virtual knee is a choice of the file (docs/knee.md, "Two calibrations"): the default
// "IFAC2000-steady" keeps its time constants nearly steady towards low extension, as the paper
// assumes, and shows the paper's behaviour over its range (C1 tracks over Theta 0.3-0.9, C2
// unstable and C3 stable at 0.3). On "IFAC2000" (gain rise with a halved natural frequency) C1
// holds only 0.55-0.9: there tracking.steps must stay in that range and low_extension.angle = 0.45.
//
// The keys are declared once, in the Serialize members below (config/option.hpp): they drive
// the reader, the bounds check of a config built in code, the TOML and JSON writers (the
// "config" echoed in summary.json) and the key table of docs/sessions.md.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/runtime/step_schedule.hpp"
#include "fesctl/sessions/common/step_list_codec.hpp"

namespace fesctl::sessions {

struct KneeRampSettings {  ///< §2.1 static experiment
  double duration_s = 60.0;
  double operating_angle = 0.7;  ///< Theta^s (§4)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(duration_s).at_least(5).at_most(600).in_unit("s").doc("pulse-width ramp 0-500 us (§2.1)"));
    a->Visit(FESCTL_NVP(operating_angle)
                 .above(0.05)
                 .below(0.95)
                 .doc("Theta^s: the operating point is the first ramp pulse width reaching it (§4: 0.7)"));
  }
};

struct KneePrbsSettings {  ///< §2.1 identification experiment
  double duration_s = 40.0;
  double amplitude_us = 15.0;        ///< +- around u^s
  int hold_samples = 2;              ///< samples per PRBS bit
  double settle_s = 5.0;             ///< at u^s before the PRBS
  double validation_fraction = 0.5;  ///< last part of the record validates
  int max_na = 3;                    ///< order comparison: na = 1..max_na, nb = 0..1, nk = 1..3

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(duration_s).at_least(4).at_most(600).in_unit("s").doc("length of the PRBS (§4: 40 s)"));
    a->Visit(FESCTL_NVP(amplitude_us)
                 .above(0)
                 .at_most(100)
                 .in_unit("us")
                 .doc("+- around the operating pulse width"));
    a->Visit(FESCTL_NVP(hold_samples).at_least(1).at_most(50).in_unit("samples").doc("samples per PRBS bit"));
    a->Visit(FESCTL_NVP(settle_s).at_least(0).at_most(60).in_unit("s").doc("held at u^s before the PRBS"));
    a->Visit(FESCTL_NVP(validation_fraction)
                 .above(0)
                 .below(1)
                 .doc("last part of the record used for validation only"));
    a->Visit(FESCTL_NVP(max_na).at_least(2).at_most(5).doc(
        "order comparison: ARX na = 1..max_na, nb = 0..1, nk = 1..3"));
  }
};

/// One controller of Table 1: pole placement with A+ = A, B+ = 1, integral action, complete
/// separation (A_o from its rise time, reference model A_m separately), gain scale k_p and the
/// pulse-width limits with anti-windup.
struct KneeControllerSettings {
  double closed_loop_rise_time_s = 0.9;  ///< t_r of A_o
  double reference_rise_time_s = 1.0;    ///< t_r of A_m
  double gain_scale = 1.0;               ///< k_p
  double u_max_us = 500.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(closed_loop_rise_time_s).above(0).at_most(10).in_unit("s").doc("t_r of A_o (Table 1)"));
    a->Visit(FESCTL_NVP(reference_rise_time_s).above(0).at_most(10).in_unit("s").doc("t_r of A_m (Table 1)"));
    a->Visit(FESCTL_NVP(gain_scale).above(0).at_most(2).doc("k_p (Table 1, Fig. 2)"));
    a->Visit(FESCTL_NVP(u_max_us).above(0).at_most(500).in_unit("us").doc(
        "upper pulse-width limit (anti-windup)"));
  }
};

struct KneeTrackingTest {  ///< Fig. 4: C1, reference steps
  double duration_s = 51.0;
  runtime::StepSchedule reference{
      0.6, {{3.0, 0.7}, {11.0, 0.9}, {19.0, 0.5}, {27.0, 0.3}, {35.0, 0.4}, {43.0, 0.8}}};
  double hold_window_s = 3.0;  ///< each hold is judged over its last seconds

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(duration_s).at_least(2).at_most(600).in_unit("s").doc("length of the tracking test"));
    double initial_angle = reference.initial();
    std::vector<runtime::Step> steps = reference.steps();
    a->Visit(config::option("initial_angle", &initial_angle)
                 .above(0)
                 .below(1)
                 .doc("reference before the first step"));
    a->Visit(
        config::option("steps", &steps)
            .in_unit("s, Theta")
            .doc(
                "reference steps [time_s, angle] (Fig. 4: 0.3-0.9; on knee \"IFAC2000\" C1 holds 0.55-0.9)"));
    reference = runtime::StepSchedule(initial_angle, std::move(steps));
    a->Visit(FESCTL_NVP(hold_window_s)
                 .above(0)
                 .at_most(60)
                 .in_unit("s")
                 .doc("each hold's RMS error and peak-to-peak over its last seconds"));
  }
};

struct KneeDisturbanceTest {  ///< Fig. 5: C1 at a constant reference, pushes and lifts
  double duration_s = 30.0;
  double angle = 0.7;
  /// < 0 pushes the shank down, > 0 lifts it: pushes at 4 and 13 s, lifts at 7.5 and 18 s
  /// (Fig. 5); at 20-21 s a lift of 8 N m that saturates the pulse width (at 0 us on the
  /// default knee; on "IFAC2000" at 500 us when the released shank falls), then recovery.
  runtime::StepSchedule external_moment_Nm{0.0,
                                           {{4.0, -2.0},
                                            {5.5, 0.0},
                                            {7.5, 2.0},
                                            {9.0, 0.0},
                                            {13.0, -2.0},
                                            {14.5, 0.0},
                                            {18.0, 2.0},
                                            {19.5, 0.0},
                                            {20.0, 8.0},
                                            {21.0, 0.0}}};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(duration_s).at_least(2).at_most(600).in_unit("s").doc("length of the disturbance test"));
    a->Visit(FESCTL_NVP(angle).above(0).below(1).doc("constant reference"));
    double initial_moment = external_moment_Nm.initial();
    std::vector<runtime::Step> steps = external_moment_Nm.steps();
    a->Visit(config::option("initial_moment_Nm", &initial_moment)
                 .at_least(-50)
                 .at_most(50)
                 .in_unit("N m")
                 .doc("external moment before the first step"));
    a->Visit(config::option("moment_steps", &steps)
                 .in_unit("s, N m")
                 .doc("external moment steps [time_s, moment_Nm]: < 0 pushes down, > 0 lifts (Fig. 5)"));
    external_moment_Nm = runtime::StepSchedule(initial_moment, std::move(steps));
  }
};

struct KneeLowExtensionTest {  ///< Figs. 6-7: C2 and C3 at low extension
  double angle = 0.3;          ///< §4 (on knee "IFAC2000": 0.45, docs/knee.md)
  double start_s = 3.0;        ///< held at Theta^s before the step down
  double duration_s = 30.0;
  double judge_window_s = 10.0;    ///< the last seconds judge stability
  double max_peak_to_peak = 0.05;  ///< above: a sustained or grown oscillation (not stable)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(angle).above(0).below(1).doc(
        "low-extension reference (§4: 0.3; on knee \"IFAC2000\" 0.45, docs/knee.md)"));
    a->Visit(
        FESCTL_NVP(start_s).at_least(0).at_most(60).in_unit("s").doc("held at Theta^s before the step down"));
    a->Visit(FESCTL_NVP(duration_s)
                 .at_least(2)
                 .at_most(600)
                 .in_unit("s")
                 .doc("length of each run, above start_s + judge_window_s"));
    a->Visit(FESCTL_NVP(judge_window_s)
                 .at_least(0.5)
                 .at_most(600)
                 .in_unit("s")
                 .doc("the last seconds judge stability"));
    a->Visit(FESCTL_NVP(max_peak_to_peak)
                 .above(0)
                 .at_most(1)
                 .doc("peak-to-peak angle in the judge window above which the run is not stable"));
  }
};

struct KneeSessionConfig {
  std::uint64_t seed = 3;
  std::string knee = "IFAC2000-steady";  ///< plants::knee_preset
  KneeRampSettings ramp;
  KneePrbsSettings prbs;
  KneeControllerSettings c1;
  KneeControllerSettings c2{0.4, 0.5, 1.0, 500.0};
  KneeControllerSettings c3{0.4, 0.5, 0.5, 250.0};
  KneeTrackingTest tracking;
  KneeDisturbanceTest disturbance;
  KneeLowExtensionTest low_extension;
  /// The declared bounds (Serialize), then the checks relating several keys; throws
  /// std::invalid_argument naming the key and value.
  void validate() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc(
        "seeds the virtual knee's goniometer noise; same seed, same numbers"));
    a->Visit(
        FESCTL_NVP(knee).doc("virtual knee preset (plants/knee_parameters.hpp, docs/knee.md): "
                             "\"IFAC2000-steady\" or \"IFAC2000\""));
    a->Visit(FESCTL_NVP(ramp).doc("static ramp and operating point (§2.1)"));
    a->Visit(FESCTL_NVP(prbs).doc("identification experiment and ARX (§2.1, §4)"));
    a->Visit(FESCTL_NVP(c1).doc("controller C1 (Table 1)"));
    a->Visit(FESCTL_NVP(c2).doc("controller C2 (Table 1)"));
    a->Visit(FESCTL_NVP(c3).doc("controller C3 (Table 1; Fig. 7: u <= 250 us)"));
    a->Visit(FESCTL_NVP(tracking).doc("tracking test of C1 (Fig. 4)"));
    a->Visit(FESCTL_NVP(disturbance).doc("disturbance test of C1 (Fig. 5)"));
    a->Visit(FESCTL_NVP(low_extension).doc("C2 and C3 at low extension (Figs. 6-7)"));
  }
};

KneeSessionConfig parse_knee_config(const std::string& toml_text, const std::string& source_name);
KneeSessionConfig load_knee_config(const std::string& path);
/// TOML text that parse_knee_config() reads back into the same configuration.
std::string format_knee_config(const KneeSessionConfig& config);
/// The same keys as a JSON object: the effective configuration echoed in summary.json.
nlohmann::json knee_config_to_json(const KneeSessionConfig& config);
/// Markdown table of every key of a knee session file (docs/sessions.md).
std::string knee_config_keys_markdown();

}  // namespace fesctl::sessions
