#pragma once
// Whether a session may build on an identified model: the estimator must have reached a
// minimum (ident::Estimate::converged: not stalled, not held at a stability bound, not out
// of iterations, B determined) and the model must reproduce data it was checked on to at
// least the session file's `identification.min_fit_percent`. A refused model stops the
// session before design (exit 2, SessionExit::model_refused) and the summary says why.
#include <string>

#include <nlohmann/json.hpp>

#include "fesctl/ident/estimate.hpp"

namespace fesctl::sessions {

/// Default of every session's `identification.min_fit_percent`, fit = 100 (1 - |y - y_hat| /
/// |y - mean y|): below 30 % the model's simulated output explains less than half of the
/// measured output's variance (1 - 0.7^2 = 0.51), and a controller designed on it is a guess.
/// The example sessions reach 69 % (S1, S2, 240 s PRBS) and 88 % (drop foot); a short 60-80 s
/// PRBS on S1 gives 35-65 %, so 30 % refuses what failed (the -140 % of a stalled fit, the 0.3 %
/// of a drop-foot model) without refusing short test runs.
inline constexpr double kDefaultMinFitPercent = 30.0;

struct ModelAcceptance {
  bool converged = false;
  std::string termination;         ///< ident::to_string(Termination)
  std::string termination_detail;  ///< the estimator's own sentence on why it stopped
  double fit_percent = 0.0;        ///< simulation fit the threshold is applied to
  std::string fit_on;              ///< which data: "validation data (last 30 %)", ...
  double min_fit_percent = 0.0;    ///< the session file's threshold
  bool accepted = false;
  std::string refusal;  ///< why not accepted; names the fit and the threshold
  nlohmann::json to_json() const;
};

/// Judges an estimate (converged, how it stopped) with the fit `fit_percent` obtained on
/// `fit_on`. `what` names the model in the refusal ("the identified model (deg F = 1)").
ModelAcceptance judge_model(bool converged, ident::Termination termination,
                            const std::string& termination_detail, double fit_percent,
                            const std::string& fit_on, double min_fit_percent, const std::string& what);

}  // namespace fesctl::sessions
