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

/// Default of every session's `identification.min_fit_percent`: a model whose simulated
/// output misses more than half of the measured output's variation around its mean
/// (fit = 100 (1 - |y - y_hat| / |y - mean y|)) is not a model to design a controller on.
inline constexpr double kDefaultMinFitPercent = 50.0;

struct ModelAcceptance {
  bool converged = false;
  std::string termination;         ///< ident::to_string(Termination)
  std::string termination_detail;  ///< the estimator's own sentence on why it stopped
  double fit_percent = 0.0;        ///< simulation fit the threshold is applied to
  std::string fit_on;              ///< which data: "validation data (last 30 %)", ...
  double min_fit_percent = 0.0;    ///< the session file's threshold
  bool accepted = false;
  std::string refusal;             ///< why not accepted; names the fit and the threshold
  nlohmann::json to_json() const;
};

/// Judges an estimate (converged, how it stopped) with the fit `fit_percent` obtained on
/// `fit_on`. `what` names the model in the refusal ("the identified model (deg F = 1)").
ModelAcceptance judge_model(bool converged, ident::Termination termination, const std::string& termination_detail,
                            double fit_percent, const std::string& fit_on, double min_fit_percent,
                            const std::string& what);

}  // namespace fesctl::sessions
