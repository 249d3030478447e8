#pragma once
// Configuration of the drop-foot ILC session (Seel/Schauer/Raisch 2013 §3-§5), read from
// a TOML file with strict validation (unknown keys and impossible values are rejected by
// name). Defaults are the seed's: 50 Hz, swing phases of at most 0.8 s (40 samples),
// diagonal learning matrix with lambda = 0.6 and phase lead = relative degree (Bild 7),
// zero-phase 2nd-order Butterworth Q at 5 Hz (§4), model structure of (7).
//
// The keys are declared once, in the Serialize members below (config/option.hpp): unit,
// bounds and description drive the reader, the bounds check of a config built in code,
// the TOML and JSON writers (the "config" echoed in summary.json) and the key table of
// docs/sessions.md. validate() adds the checks that relate several keys.
#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/plants/foot_model.hpp"
#include "fesctl/plants/foot_swing_geometry.hpp"
#include "fesctl/sessions/common/model_acceptance.hpp"
#include "fesctl/sessions/drop_foot/foot_calibration.hpp"

namespace fesctl::sessions {

struct DropFootSwing {
  int pass_length = 40;          ///< n_bar: 0.8 s at 50 Hz (§3)
  double stance_s = 0.7;         ///< unstimulated stance between swing phases
  double stance_jitter_s = 0.06; ///< uniform +- jitter of the stance duration

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(pass_length).at_least(2).at_most(500).in_unit("samples")
                 .doc("n_bar: longest swing phase (40 = 0.8 s at 50 Hz, §3)"));
    a->Visit(FESCTL_NVP(stance_s).at_most(3600).at_least(0).in_unit("s").doc(
        "unstimulated stance between swing phases"));
    a->Visit(FESCTL_NVP(stance_jitter_s)
                 .at_most(3600)
                 .at_least(0)
                 .in_unit("s")
                 .doc("uniform +- jitter of the stance duration, at most stance_s"));
  }
};

/// Trapezoid first profile (§3): ramps up over rise_s from the start of the profile
/// window (phase lead samples before the swing), holds `level`, ramps down over fall_s
/// at its end.
struct TrapezoidProfile {
  double level = 0.2;
  double rise_s = 0.2;
  double fall_s = 0.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(level).at_least(0).at_most(1).doc("held normalised pulse width of the trapezoid (§3)"));
    a->Visit(FESCTL_NVP(rise_s).at_most(3600).at_least(0).in_unit("s").doc(
        "ramp up from the start of the profile window"));
    a->Visit(
        FESCTL_NVP(fall_s).at_most(3600).at_least(0).in_unit("s").doc("ramp down at the end of the window"));
  }
};

struct DropFootIdentification {
  int profiles = 8;          ///< typical stimulation profiles recorded before learning
  double level_min = 0.3;    ///< their trapezoid levels span [level_min, level_max]
  double level_max = 0.7;
  double excitation = 0.06;  ///< +- random steps on top (held 3 samples)
  /// oe: output error (simulation error, suits the lifted model P); arx: least squares.
  std::string method = "oe";
  int na = 1;                ///< orders of (7): first-order denominator (A or F) ...
  int nb = 1;                ///< ... with b_0, b_1 ...
  int nk_min = 6;            ///< ... and a delay searched in [nk_min, nk_max]
  int nk_max = 14;
  /// The model's simulation fit on the identification record must reach this, or the
  /// session stops before design (model_acceptance.hpp).
  double min_fit_percent = kDefaultMinFitPercent;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(profiles).at_least(1).at_most(1000).doc("typical stimulation profiles recorded before learning (§4)"));
    a->Visit(FESCTL_NVP(level_min).at_least(0).at_most(1).doc("lowest trapezoid level of the profiles"));
    a->Visit(FESCTL_NVP(level_max).at_least(0).at_most(1).doc("highest trapezoid level, at least level_min"));
    a->Visit(FESCTL_NVP(excitation).at_least(0).at_most(0.5).doc("+- random steps on top (held 3 samples)"));
    a->Visit(FESCTL_NVP(method).doc("\"oe\" (output error, suits the lifted model P) or \"arx\" (least squares)"));
    a->Visit(FESCTL_NVP(na).at_least(1).at_most(5).doc("denominator order of (7)"));
    a->Visit(FESCTL_NVP(nb).at_least(0).at_most(5).doc("numerator order of (7): b_0 .. b_nb"));
    a->Visit(FESCTL_NVP(nk_min).at_least(0).at_most(40).in_unit("samples").doc("smallest delay searched"));
    a->Visit(FESCTL_NVP(nk_max).at_least(0).at_most(40).in_unit("samples").doc("largest delay searched, at least nk_min"));
    a->Visit(FESCTL_NVP(min_fit_percent)
                 .at_least(0)
                 .at_most(100)
                 .in_unit("%")
                 .doc("smallest accepted fit of the model on the identification record (all profiles); below "
                      "it, or "
                      "when the estimator did not converge, the session stops before design (exit 2)"));
  }
};

struct DropFootLearning {
  std::string learning_matrix = "diagonal";  ///< diagonal | inversion | model_inverse
  double lambda = 0.6;                        ///< L_diag gain (Bild 7: 0.6)
  double l1 = 0.0;                            ///< L_inv(l1, l2); both 0: designed by min gamma
  double l2 = 0.0;
  int phase_lead = -1;                        ///< -1: relative degree of the identified model
  std::string q_filter = "butterworth";       ///< butterworth | identity
  int q_order = 2;
  double q_cutoff_hz = 5.0;
  /// row_normalised (default): unit DC gain in every row; truncated: the plain symmetric
  /// Toeplitz Q of §4, whose edge rows shrink the profile ends by ~40 % every pass.
  std::string q_edge = "row_normalised";
  double high_angle_weight = 1.0;             ///< §6 asymmetric law; 1 = linear law (1)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(learning_matrix).doc("\"diagonal\", \"inversion\" or \"model_inverse\""));
    a->Visit(FESCTL_NVP(lambda).at_least(0).at_most(10).doc("L_diag gain (Bild 7: 0.6); --lambda overrides"));
    a->Visit(
        FESCTL_NVP(l1).at_least(-1000).at_most(1000).doc("L_inv(l1, l2); both 0: designed by min gamma"));
    a->Visit(FESCTL_NVP(l2).at_least(-1000).at_most(1000).doc("see l1"));
    a->Visit(FESCTL_NVP(phase_lead).at_least(-1).at_most(40).in_unit("samples")
                 .doc("-1: the relative degree of the identified model"));
    a->Visit(FESCTL_NVP(q_filter).doc("\"butterworth\" (zero-phase, §4) or \"identity\""));
    a->Visit(FESCTL_NVP(q_order).at_least(1).at_most(12).doc("Butterworth order"));
    a->Visit(FESCTL_NVP(q_cutoff_hz)
                 .at_most(1000)
                 .above(0)
                 .in_unit("Hz")
                 .doc("Q cut-off, below the Nyquist frequency"));
    a->Visit(FESCTL_NVP(q_edge).doc("\"row_normalised\" (unit DC gain in every row) or \"truncated\" (plain Toeplitz Q of §4)"));
    a->Visit(FESCTL_NVP(high_angle_weight).at_least(0).at_most(1).doc("§6 asymmetric law; 1 = linear law (1)"));
  }
};

struct DropFootConfig {
  std::uint64_t seed = 1;
  int strides = 12;
  DropFootSwing swing;
  plants::FootParameters foot;
  plants::FootSwingGeometry geometry;
  plants::SwingReferenceShape reference;
  DropFootIdentification identification;
  DropFootLearning learning;
  TrapezoidProfile first_profile;
  /// §3 calibration for a real stimulator (the pitch range is geometry.pitch_min/max_deg).
  FootCalibration calibration;
  /// The declared bounds (Serialize), then the checks relating several keys; throws
  /// std::invalid_argument naming the key and value.
  void validate() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc(
        "seeds the virtual foot's noise and the excitation; same seed, same numbers"));
    a->Visit(FESCTL_NVP(strides).at_least(1).at_most(10000).doc("strides walked; --strides overrides"));
    a->Visit(FESCTL_NVP(swing).doc("swing and stance phases"));
    a->Visit(FESCTL_NVP(learning).doc("learning law (1), L and Q (§4, §6)"));
    a->Visit(FESCTL_NVP(first_profile).doc("trapezoid first profile (§3)"));
    a->Visit(FESCTL_NVP(identification).doc("typical profiles recorded before learning and the model (7)"));
    a->Visit(
        FESCTL_NVP(calibration)
            .doc("on a real stimulator (--devices): current and the pulse widths of u = 0+ and u = 1 (§3)"));
    a->Table("reference", "natural swing-phase foot angle (normalised)", [&](auto& t) {
      using config::option;
      t.Visit(option("start", &reference.start).at_least(-1).at_most(2).doc("angle at toe-off"));
      t.Visit(option("peak", &reference.peak).at_least(-1).at_most(2).doc("highest angle"));
      t.Visit(option("end", &reference.end).at_least(-1).at_most(2).doc("angle at heel strike"));
      t.Visit(option("rise_fraction", &reference.rise_fraction).above(0).at_most(1)
                  .doc("part of the swing spent rising to the peak"));
    });
    a->Table("geometry", "toe-contact curve c(k) from ankle height and foot length", [&](auto& t) {
      using config::option;
      t.Visit(option("foot_length_m", &geometry.foot_length_m)
                  .at_most(2)
                  .above(0)
                  .in_unit("m")
                  .doc("ankle to toe"));
      t.Visit(option("ankle_height_start_m", &geometry.ankle_height_start_m)
                  .at_most(2)
                  .at_least(0)
                  .in_unit("m")
                  .doc("at toe-off"));
      t.Visit(option("ankle_height_end_m", &geometry.ankle_height_end_m)
                  .at_most(2)
                  .at_least(0)
                  .in_unit("m")
                  .doc("at heel strike"));
      t.Visit(option("ankle_height_bump_m", &geometry.ankle_height_bump_m)
                  .at_most(2)
                  .at_least(0)
                  .in_unit("m")
                  .doc("clearance bump mid-swing"));
      t.Visit(option("pitch_min_deg", &geometry.pitch_min_deg)
                  .at_least(-90)
                  .at_most(90)
                  .in_unit("deg")
                  .doc("foot pitch of normalised angle 0"));
      t.Visit(option("pitch_max_deg", &geometry.pitch_max_deg)
                  .at_least(-90)
                  .at_most(90)
                  .in_unit("deg")
                  .doc("foot pitch of normalised angle 1, above pitch_min_deg"));
    });
    a->Table("foot", "virtual foot (plants/foot_model.hpp)", [&](auto& t) {
      using config::option;
      t.Visit(option("substeps", &foot.substeps).at_least(1).at_most(1000)
                  .doc("integration steps per sample; enough to resolve the ankle and activation dynamics"));
      t.Visit(option("recruitment_threshold", &foot.recruitment_threshold).at_least(0).below(1)
                  .doc("normalised pulse width where recruitment starts"));
      t.Visit(option("recruitment_saturation", &foot.recruitment_saturation)
                  .at_least(0)
                  .at_most(1)
                  .doc("normalised pulse width of full recruitment, above the threshold"));
      t.Visit(option("recruitment_sigmoid", &foot.recruitment_sigmoid).at_least(0).at_most(1)
                  .doc("0: linear ramp, 1: S-shaped (smoothstep)"));
      t.Visit(option("activation_delay_samples", &foot.activation_delay_samples).at_least(0).at_most(100)
                  .in_unit("samples").doc("dead time of the activation"));
      t.Visit(option("activation_time_constant_s", &foot.activation_time_constant_s)
                  .at_most(3600)
                  .above(0)
                  .in_unit("s")
                  .doc("first-order activation"));
      t.Visit(option("muscle_gain", &foot.muscle_gain)
                  .at_most(100)
                  .above(0)
                  .doc("static normalised angle per unit activation"));
      t.Visit(option("creep_ratio", &foot.creep_ratio).at_most(100).at_least(0).doc("kappa"));
      t.Visit(option("creep_time_constant_s", &foot.creep_time_constant_s)
                  .at_most(3600)
                  .above(0)
                  .in_unit("s")
                  .doc("tau_creep"));
      t.Visit(option("ankle_natural_frequency_hz", &foot.ankle_natural_frequency_hz)
                  .at_most(1000)
                  .above(0)
                  .in_unit("Hz")
                  .doc("ankle dynamics"));
      t.Visit(option("ankle_damping_ratio", &foot.ankle_damping_ratio)
                  .at_most(100)
                  .above(0)
                  .doc("ankle dynamics"));
      t.Visit(option("fatigue_time_constant_s", &foot.fatigue_time_constant_s)
                  .at_most(3600)
                  .above(0)
                  .in_unit("s")
                  .doc("fatigue while stimulated"));
      t.Visit(option("recovery_time_constant_s", &foot.recovery_time_constant_s)
                  .at_most(3600)
                  .above(0)
                  .in_unit("s")
                  .doc("recovery while not"));
      t.Visit(
          option("sensor_noise_std", &foot.sensor_noise_std).at_most(10).at_least(0).doc("normalised angle"));
      t.Visit(option("stride_gain_std", &foot.stride_gain_std).at_least(0).below(0.5).doc("relative, per stride"));
      t.Visit(option("stride_offset_std", &foot.stride_offset_std)
                  .at_most(10)
                  .at_least(0)
                  .doc("normalised angle, per stride"));
    });
  }
};

DropFootConfig parse_drop_foot_config(const std::string& toml_text, const std::string& source_name);
DropFootConfig load_drop_foot_config(const std::string& path);
/// TOML text that parse_drop_foot_config() reads back into the same configuration.
std::string format_drop_foot_config(const DropFootConfig& config);
/// The same keys as a JSON object: the effective configuration echoed in summary.json.
nlohmann::json drop_foot_config_to_json(const DropFootConfig& config);
/// Markdown table of every key of a drop-foot session file (docs/sessions.md).
std::string drop_foot_config_keys_markdown();

}  // namespace fesctl::sessions
