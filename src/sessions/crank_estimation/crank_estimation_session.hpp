#pragma once
// `fesctl session crank-estimation`: the EKF's Tests A and B in both sensor
// configurations and Test P with the active-torque estimate (thesis §5.4.3-5.4.4,
// simulation/crank_estimation_trial.hpp). Writes summary.json (tests, active_torque,
// subject, config), logs/<test>_<sensors>.csv journalled while each test runs, Figs.
// 5.14-5.17 (sector disk) and the active torque, and report.html.
#include <string>
#include <vector>

#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/crank_estimation/crank_estimation_config.hpp"
#include "fesctl/simulation/crank_estimation_trial.hpp"

namespace fesctl::sessions {

SessionDefinition crank_estimation_session();

/// What the figures draw, gathered from the journalled samples (every 4th t_k step: 50 Hz).
struct CrankEstimationTraces {
  std::vector<simulation::CrankEstimationSample> test_a, test_b, test_p;  ///< sector disk for A and B
};

/// The figures (svg) and report.html under out_dir; returns the figure paths.
std::vector<std::string> write_crank_estimation_report(const simulation::CrankEstimationResult& result,
                                                       const CrankEstimationTraces& traces,
                                                       const std::string& out_dir, bool plots);

}  // namespace fesctl::sessions
