// judge_model: the rule of docs/sessions.md, "A model that did not converge or does not fit
// is refused". Expected values by hand from that rule.
#include "fesctl/sessions/common/model_acceptance.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace fesctl::sessions {
namespace {

using ident::Termination;

TEST(ModelAcceptance, AcceptsAConvergedModelAtOrAboveTheThreshold) {
  const ModelAcceptance a =
      judge_model(true, Termination::converged, "ok", 50.0, "validation data", 50.0, "the model");
  EXPECT_TRUE(a.accepted);  // the threshold itself is accepted (fit >= min)
  EXPECT_TRUE(a.refusal.empty());
  EXPECT_TRUE(judge_model(true, Termination::closed_form, "", 88.1, "record", 50.0, "m").accepted);
}

TEST(ModelAcceptance, RefusesAFitBelowTheThresholdNamingFitAndThreshold) {
  const ModelAcceptance a = judge_model(true, Termination::converged, "ok", 49.94,
                                        "validation data (the last 30 %)", 50.0, "the model");
  EXPECT_FALSE(a.accepted);
  EXPECT_NE(a.refusal.find("49.9 %"), std::string::npos) << a.refusal;
  EXPECT_NE(a.refusal.find("identification.min_fit_percent = 50 %"), std::string::npos) << a.refusal;
  EXPECT_NE(a.refusal.find("validation data (the last 30 %)"), std::string::npos) << a.refusal;
  EXPECT_FALSE(a.to_json().at("accepted").get<bool>());
  EXPECT_EQ(a.to_json().at("refusal").get<std::string>(), a.refusal);
}

TEST(ModelAcceptance, RefusesANonFiniteFit) {
  EXPECT_FALSE(judge_model(true, Termination::converged, "", std::nan(""), "v", 0.0, "m").accepted);
  const ModelAcceptance a =
      judge_model(true, Termination::converged, "", -std::numeric_limits<double>::infinity(), "v", 0.0, "m");
  EXPECT_FALSE(a.accepted);
  EXPECT_TRUE(a.to_json().at("fit_percent").is_null());  // JSON holds no inf
}

TEST(ModelAcceptance, RefusesEveryTerminationButConvergedAndClosedFormWhateverTheFit) {
  // the estimator says converged = false for these (ident/estimate.hpp)
  for (Termination t : {Termination::stalled, Termination::at_bound, Termination::iteration_limit,
                        Termination::unidentifiable}) {
    const ModelAcceptance a =
        judge_model(false, t, "a root of F has |z| = 0.999", 99.0, "v", 50.0, "the model");
    EXPECT_FALSE(a.accepted) << ident::to_string(t);
    EXPECT_NE(a.refusal.find("did not converge"), std::string::npos) << a.refusal;
    EXPECT_NE(a.refusal.find(ident::to_string(t)), std::string::npos) << a.refusal;
    EXPECT_NE(a.refusal.find("|z| = 0.999"), std::string::npos) << a.refusal;
  }
}

TEST(ModelAcceptance, AcceptedExactlyWhenConvergedAndFitReachesThreshold) {
  // property over a grid of fits and thresholds
  for (double fit = -20.0; fit <= 100.0; fit += 7.5) {
    for (double min = 0.0; min <= 100.0; min += 12.5) {
      for (bool converged : {true, false}) {
        const ModelAcceptance a = judge_model(
            converged, converged ? Termination::converged : Termination::stalled, "", fit, "v", min, "m");
        EXPECT_EQ(a.accepted, converged && fit >= min) << fit << " " << min << " " << converged;
        EXPECT_EQ(a.refusal.empty(), a.accepted);
      }
    }
  }
}

}  // namespace
}  // namespace fesctl::sessions
