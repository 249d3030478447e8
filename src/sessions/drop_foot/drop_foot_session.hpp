#pragma once
// The drop-foot ILC session (Seel/Schauer/Raisch 2013 §3-§5) on the virtual foot:
//
//  1. identification: `profiles` typical stimulation profiles (trapezoids with small random
//     steps) are applied for whole swing phases; a first-order ARX model with delay, the
//     structure of (7), is fitted by least squares with nk searched for the least loss (§4);
//  2. design: lifted P (3) with phase lead = relative degree, the learning matrix
//     (L_diag(lambda), L_inv(l1, l2) designed by min gamma, or P^-1) and the zero-phase
//     Butterworth Q, with gamma (5) of the design reported;
//  3. learning, each stride one run of the runtime loop (foot_rig.hpp): strides of stance (no stimulation, except the phase-lead samples of the
//     profile just before toe-off) and swing phase of at most n_bar samples; the swing
//     ends at the first sample below the toe-contact curve c(k) (§3), and the learner gets
//     the n_j samples measured up to there (1). The profile window u(1-phi)..u(n_bar-phi)
//     ends phi samples before the swing; its last value is held until the swing ends. The simulation also runs a copy of the foot
//     through the whole swing without abort, which gives the max-pass-length error.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/ident/estimate.hpp"
#include "fesctl/ilc/full_pass_condition.hpp"
#include "fesctl/sessions/common/model_acceptance.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/common/session_stages.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_config.hpp"

namespace fesctl::devices {
class Stimulator;
class Ergometer;
}  // namespace fesctl::devices
namespace fesctl::runtime {
class Clock;
}  // namespace fesctl::runtime

namespace fesctl::sessions {

struct DropFootIdentified {
  std::vector<double> num;  ///< B, lowest power of q^-1 first
  std::vector<double> den;  ///< A, a_0 = 1
  int nk = 0;
  double fit_percent = 0.0;  ///< simulation fit on the identification record (all profiles)
  int samples = 0;
  bool converged = false;  ///< ident::Estimate::converged of the chosen delay's estimate
  ident::Termination termination = ident::Termination::iteration_limit;
  std::string termination_detail;
  /// converged and fit_percent >= identification.min_fit_percent; refused: no design, no learning
  ModelAcceptance acceptance;
};

struct DropFootDesign {
  std::string learning_matrix;
  double lambda = 0.0;
  double l1 = 0.0;
  double l2 = 0.0;
  int phase_lead = 0;
  double gamma = 0.0;        ///< (5) of the L used, on the identified model
  double gamma_2norm = 0.0;
  double best_lambda = 0.0;  ///< L_diag design (Bild 6) on the identified model
  double best_gamma = 0.0;
  double monotone_lambda_max = 0.0;
};

struct DropFootStride {
  int stride = 0;                   ///< j = 1, 2, ...
  int pass_length = 0;              ///< n_j
  double error_l1_measured = 0.0;   ///< ||H_{n_j} e_j||_1 (what the learner sees)
  double error_l1_mpl = 0.0;        ///< ||e_j||_1 of the maximum-pass-length error (simulation only)
  std::vector<double> profile;      ///< u_j (n_bar samples, u(1-phi) .. u(n_bar-phi))
  std::vector<double> angle_measured;  ///< y_j(1..n_j)
  std::vector<double> angle_mpl;       ///< y_j(1..n_bar) had the swing not been cut (simulation only)
  double fatigue = 1.0;             ///< muscle fatigue state at the end of the stride
};

struct DropFootResult {
  int full_pass_length = 0;
  /// The foot was simulated: the uncut (MPL) swings and the fatigue state are known. On
  /// real devices they are not (error_l1_mpl, angle_mpl and fatigue are not reported).
  bool simulated = true;
  std::string devices = "sim";  ///< the --devices text
  DropFootIdentified model;
  DropFootDesign design;
  std::vector<double> reference;          ///< r(1..n_bar)
  std::vector<double> toe_contact_curve;  ///< c(1..n_bar)
  std::vector<DropFootStride> strides;
  /// What ran and what did not: identification profiles, identification, design, learning.
  SessionStages stages;
  /// The full-pass condition of §2.2 / footnote 3 (delta_y < Delta and gamma < 1) on the
  /// identified P and the Q used, with delta_y also from the measured passes; empty when
  /// the model was refused.
  std::optional<ilc::FullPassCondition> full_pass_condition;
  /// First stride (1-based) that reaches the full pass length, 0 if none.
  int first_full_stride() const;
  /// First stride from which every stride has the full pass length (what the condition
  /// predicts), 0 when the last stride was cut.
  int full_from_stride() const;
};

/// Runs the whole session. Every stride runs through the runtime loop (foot_rig.hpp);
/// when loop_log_dir is not empty its ticks are journalled to
/// <loop_log_dir>/stride_NN.csv, otherwise no files are written. Throws
/// std::invalid_argument on a bad configuration and std::runtime_error when
/// identification or design fails or the supervisor stops a stride. A model that is
/// refused (model.acceptance) ends the session before design: no strides, and `stages` says so.
DropFootResult run_drop_foot_session(const DropFootConfig& config, const std::string& loop_log_dir = "");

/// The devices a drop-foot session runs on: the loop's view (foot_rig.hpp: pulse widths
/// u * kFootFullScalePulseWidthUs on channel 0, the normalised pitch y in angle_rad) and,
/// in simulation only, the virtual foot (stride draws, the uncut replay, fatigue).
class SimulatedFootWorld;

struct FootDevices {
  devices::Stimulator& stimulator;
  devices::Ergometer& pitch_sensor;
  runtime::Clock& clock;
  SimulatedFootWorld* world = nullptr;  ///< null on real devices
  std::string spec = "sim";
};

/// The same session on given devices (real ones through foot_calibration.hpp's adapters).
DropFootResult run_drop_foot_session(const DropFootConfig& config, FootDevices& devices,
                                     const std::string& loop_log_dir);

struct DropFootOutputs {
  nlohmann::json document;           ///< what DIR/summary.json holds
  std::vector<std::string> figures;  ///< paths of the figures written
};

/// Writes DIR/strides.csv, and, when plots and gnuplot is available, the figures
/// profiles.svg/.png, angles.svg/.png and convergence.svg/.png (Bild 2 / Bild 7), then
/// DIR/summary.json: the header, the result and the figures' paths.
DropFootOutputs write_drop_foot_outputs(const DropFootResult& result, const DropFootConfig& config,
                                        const std::string& out_dir,
                                        const SessionHeader& header = {"drop-foot-ilc", "session drop-foot-ilc"},
                                        bool plots = true);

}  // namespace fesctl::sessions
