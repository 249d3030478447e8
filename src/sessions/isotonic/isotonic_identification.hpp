#pragma once
// Stage 2 of the isotonic session: the pulse-width -> cadence model from Test PRBS
// (seed 000 §3.2 and §4.1, thesis §6.3.3).
//
//  1. cut the start-up transient (prbs.trim_start_s);
//  2. remove mean and linear drift (fatigue) from input and output, seed 000 §3.2
//     ("nachdem Mittelwerte und lineare Drift ... entfernt wurden");
//  3. nk by correlation analysis of the prewhitened data (seed 000 §4.1 found nk = 3);
//     when that is inconclusive (no lag, or only the last one searched, significant), the
//     delay of the best-fitting first-order model;
//  4. output-error models q^-nk B/F (prediction-error method) with deg F = 1..max_den_order
//     and the configured B (seed 000 Bild 9 compares deg F = 1, 2, 3), estimated on the
//     first 70 % and compared
//     by their simulation fit on the last 30 %; the simplest model within 2 points of the
//     best fit is kept (seed 000: "Folglich wurde das einfachste Modell ...
//     verwendet").
//
// Seed 000 §3.2 fits H_p by plain least squares (ARX). With the intra-cycle ripple on the
// cadence the equation error is coloured and ARX is biased towards a faster, weaker model
// (a test with model M1 and a 2 rpm ripple gave 0.19 instead of 0.23 rpm/us); the output-
// error model is consistent for any output disturbance, and it is exactly the H_p = B/F of
// seed 000 (1), so it is used here.
//
// Seed 000 §4.1 writes "deg B = 1" but its Table 2 models have a constant B (b_0 q^-3);
// we follow Table 2: num_coeffs = 1 is deg B = 0.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/ident/estimate.hpp"
#include "fesctl/model/transfer_function.hpp"
#include "fesctl/sessions/common/model_acceptance.hpp"
#include "fesctl/sessions/common/trial_record.hpp"
#include "fesctl/sessions/isotonic/isotonic_config.hpp"

namespace fesctl::sessions {

struct CandidateModel {
  int den_degree = 0;
  int nb = 0;
  int nk = 0;
  std::vector<double> B, F;       ///< lowest power first
  double fit_validation_percent = 0.0;
  double fit_estimation_percent = 0.0;
  bool converged = false;  ///< the estimator reached a minimum (ident::Estimate::converged)
  ident::Termination termination = ident::Termination::iteration_limit;
  std::string termination_detail;
  std::vector<double> response;   ///< simulated cadence over the whole record, trend restored
};

struct IdentificationResult {
  int nk = 0;
  std::string nk_method;                  ///< "correlation", or the fallback and why
  std::vector<double> delay_correlation;  ///< r(0..max_delay)
  double delay_bound = 0.0;
  std::vector<CandidateModel> candidates;  ///< deg F = 1..max, in that order
  std::size_t chosen = 0;                  ///< index into candidates
  /// Whether the chosen model may be designed on: converged, validation fit at least
  /// identification.min_fit_percent. Refused: the session stops before design.
  ModelAcceptance acceptance;
  model::TransferFunction plant{poly::Polynomial{1.0}, poly::Polynomial{1.0}, 1, 1.0};
  double dc_gain_rpm_per_us = 0.0;
  double time_constant_s = 0.0;  ///< of the dominant (slowest) pole: -Ts / ln|p|
  double rise_time_s = 0.0;      ///< 10-90 % of the model's step response (Table 2 "Anstiegszeit")
  std::vector<double> t_s;       ///< time axis of the identification record (after the trim)
  std::vector<double> u_us, y_rpm;
  /// summary.json "model": nk and how, DC gain, time constant, rise time, B, F, the
  /// candidates with their fits, the delay correlation (not the signals).
  nlohmann::json to_json() const;
};

/// Test PRBS's pulse-width sequence (seed 000 §4.1), one value per sample: a maximal-length
/// sequence of config.prbs.register_bits bits held bit_samples each, mean +- amplitude, its
/// phase from config.seed.
std::vector<double> prbs_pulse_widths_us(const IsotonicConfig& config);

/// Throws std::runtime_error when no model can be identified (e.g. the PRBS test stopped
/// early), naming the reason. A model that can be estimated but not accepted is returned
/// with acceptance.accepted = false and the reason.
IdentificationResult identify_cadence_model(const TrialRecord& prbs, const IsotonicConfig& config);

}  // namespace fesctl::sessions
