#pragma once
// Configuration of the drop-foot ILC session (Seel/Schauer/Raisch 2013 §3-§5), read from
// a TOML file with strict validation (unknown keys and impossible values are rejected by
// name). Defaults are the seed's: 50 Hz, swing phases of at most 0.8 s (40 samples),
// diagonal learning matrix with lambda = 0.6 and phase lead = relative degree (Bild 7),
// zero-phase 2nd-order Butterworth Q at 5 Hz (§4), model structure of (7).
#include <cstdint>
#include <string>

#include "fesctl/plants/foot_model.hpp"
#include "fesctl/plants/foot_swing_geometry.hpp"

namespace fesctl::sessions {

struct DropFootSwing {
  int pass_length = 40;          ///< n_bar: 0.8 s at 50 Hz (§3)
  double stance_s = 0.7;         ///< unstimulated stance between swing phases
  double stance_jitter_s = 0.06; ///< uniform +- jitter of the stance duration
};

/// Trapezoid first profile (§3): ramps up over rise_s from the start of the profile
/// window (phase lead samples before the swing), holds `level`, ramps down over fall_s
/// at its end.
struct TrapezoidProfile {
  double level = 0.2;
  double rise_s = 0.2;
  double fall_s = 0.0;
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
  /// Throws std::invalid_argument naming the key and value.
  void validate() const;
};

DropFootConfig parse_drop_foot_config(const std::string& toml_text, const std::string& source_name);
DropFootConfig load_drop_foot_config(const std::string& path);

}  // namespace fesctl::sessions
