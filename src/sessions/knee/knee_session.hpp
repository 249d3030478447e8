#pragma once
// The knee-angle session of seed 003 (Schauer & Hunt, IFAC 2000) on the virtual knee:
//
//  1. §2.1 static experiment: the pulse-width ramp 0-500 us at the preset's current (full
//     extension at 500 us chooses the current), the static curve, the operating point
//     (Theta^s, u^s) as the first ramp sample reaching Theta^s;
//  2. §2.1 identification: a PRBS around u^s, detrended, split into estimation and
//     validation parts; ARX na = 2, nb = 0, nk = 2 (§4) and an order comparison;
//  3. §3 design: C1, C2, C3 (Table 1) by pole placement on the identified model, and the
//     same specifications on model (14) for their margins beside;
//  4. evaluation on the virtual knee: the tracking test of C1 (Fig. 4), its disturbance test
//     with pushes, lifts and a push that saturates the pulse width (Fig. 5), C2 (Fig. 6) and
//     C3 (Fig. 7) at low extension. Stability is judged from the run: a sustained or grown
//     oscillation of more than low_extension.max_peak_to_peak is not stable.
#include <complex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/design/closed_loop.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/knee/knee_config.hpp"
#include "fesctl/simulation/knee_closed_loop.hpp"

namespace fesctl::sessions {

struct KneeRampResult {
  double current_mA = 0.0;
  double operating_angle = 0.0;                             ///< Theta^s
  double operating_pulse_width_us = 0.0;                    ///< u^s from the ramp
  double angle_at_max_pulse_width = 0.0;                    ///< the knee's static curve at 500 us
  std::vector<double> t_s, pulse_width_us, angle;           ///< the ramp as measured
  std::vector<double> static_pulse_width_us, static_angle;  ///< the knee's static curve
  nlohmann::json to_json() const;
};

struct KneeOrderCandidate {
  int na = 0, nb = 0, nk = 0;
  double fit_validation_percent = 0.0;
  double loss_estimation = 0.0;  ///< mean squared one-step prediction error
  nlohmann::json to_json() const;
};

struct KneeIdentifiedModel {
  std::vector<double> A, B;
  int nk = 0;
  std::vector<std::complex<double>> poles;
  double dc_gain = 0.0;  ///< per us
  double fit_estimation_percent = 0.0;
  double fit_validation_percent = 0.0;
  int estimation_samples = 0, validation_samples = 0;
  std::vector<KneeOrderCandidate> order_comparison;
  /// The PRBS record (absolute values) and the model's simulated output over it.
  std::vector<double> t_s, pulse_width_us, angle, angle_simulated;
  nlohmann::json to_json() const;
};

/// The plant's own linearisation at Theta^s (plants::linearise_knee), for comparison.
struct KneeLinearisationSummary {
  double angle = 0.0;
  double pulse_width_us = 0.0;
  std::vector<std::complex<double>> poles;  ///< the dominant pair
  double dc_gain = 0.0;
  double damping_ratio = 0.0;
  double natural_frequency_rad_s = 0.0;
  nlohmann::json to_json() const;
};

struct KneeControllerDesign {
  std::string name;  ///< "C1" ..
  KneeControllerSettings settings;
  design::Margins margins;          ///< on the identified model
  bool stable = false;              ///< nominal loop on the identified model
  design::Margins margins_model14;  ///< the same specification on model (14)
  bool stable_model14 = false;
  design::RstPolynomials rst;  ///< designed on the identified model
  nlohmann::json to_json() const;
};

struct KneeHold {  ///< one reference level of the tracking test, judged over its last seconds
  double angle = 0.0;
  double rms_error = 0.0;  ///< RMS of r - y
  double peak_to_peak = 0.0;
  nlohmann::json to_json() const;
};

struct KneeTrackingResult {
  simulation::KneeLoopRecord run;
  std::vector<KneeHold> holds;
  std::vector<double> desired;  ///< y_m: the nominal loop's response to r (identified model)
  double rms_error = 0.0;       ///< RMS of y_m - y over the test
  double max_abs_error = 0.0;
  nlohmann::json to_json() const;
};

struct KneeDisturbanceResult {
  simulation::KneeLoopRecord run;
  double largest_deviation = 0.0;  ///< max |r - y|
  long saturated_samples = 0;
  double final_error = 0.0;  ///< |r - y| averaged over the last second
  nlohmann::json to_json() const;
};

struct KneeLowExtensionRun {
  simulation::KneeLoopRecord run;
  bool stable = false;
  double peak_to_peak = 0.0;  ///< over the judge window
  double growth = 0.0;        ///< second half's peak-to-peak over the first's
  double rms_error = 0.0;     ///< RMS of r - y over the judge window
  long saturated_samples = 0;
  nlohmann::json to_json() const;  ///< stable, oscillation_amplitude (= peak_to_peak / 2), ...
};

struct KneeSessionResult {
  SessionHeader header{"knee", "session knee"};
  KneeRampResult ramp;
  KneeIdentifiedModel model;
  KneeLinearisationSummary linearisation;
  std::vector<KneeControllerDesign> designs;  ///< C1, C2, C3
  KneeTrackingResult tracking;
  KneeDisturbanceResult disturbance;
  KneeLowExtensionRun low_c2, low_c3;
  double low_extension_angle = 0.0;
  std::vector<std::string> journals;  ///< CSV paths written
  std::vector<std::string> figures;
  std::string report_path;
  /// The summary document: summary.json and what --json prints.
  nlohmann::json to_json(const KneeSessionConfig& config) const;
};

/// Runs stages 1-4. When journal_dir is not empty each run is journalled to
/// <journal_dir>/<run>.csv (closed-loop runs flushed while they run). Throws
/// std::invalid_argument on a bad configuration and std::runtime_error when a design fails.
KneeSessionResult run_knee_session(const KneeSessionConfig& config, const std::string& journal_dir = "");

/// Writes the figures (Figs. 4-7, the ramp and the identification) when plots and gnuplot is
/// available, report.html and summary.json into out_dir; fills result's figures and report
/// path and returns the summary document.
nlohmann::json write_knee_outputs(KneeSessionResult& result, const KneeSessionConfig& config,
                                  const std::string& out_dir, bool plots = true);

}  // namespace fesctl::sessions
