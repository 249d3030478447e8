#include "fesctl/sessions/common/model_acceptance.hpp"

#include <cmath>

#include <fmt/format.h>

namespace fesctl::sessions {

nlohmann::json ModelAcceptance::to_json() const {
  nlohmann::json j;
  j["accepted"] = accepted;
  j["converged"] = converged;
  j["termination"] = termination;
  j["termination_detail"] = termination_detail;
  j["fit_percent"] = std::isfinite(fit_percent) ? nlohmann::json(fit_percent) : nlohmann::json(nullptr);
  j["fit_on"] = fit_on;
  j["min_fit_percent"] = min_fit_percent;
  if (!accepted) j["refusal"] = refusal;
  return j;
}

ModelAcceptance judge_model(bool converged, ident::Termination termination,
                            const std::string& termination_detail, double fit_percent,
                            const std::string& fit_on, double min_fit_percent, const std::string& what) {
  ModelAcceptance a;
  a.converged = converged;
  a.termination = ident::to_string(termination);
  a.termination_detail = termination_detail;
  a.fit_percent = fit_percent;
  a.fit_on = fit_on;
  a.min_fit_percent = min_fit_percent;
  if (!converged) {
    a.refusal = fmt::format("{} did not converge ({}: {})", what, a.termination, a.termination_detail);
  } else if (!(fit_percent >= min_fit_percent)) {  // a NaN fit is refused too
    a.refusal = fmt::format("{} fits the {} to {:.1f} %, below identification.min_fit_percent = {} %", what,
                            fit_on, fit_percent, min_fit_percent);
  }
  a.accepted = a.refusal.empty();
  return a;
}

}  // namespace fesctl::sessions
