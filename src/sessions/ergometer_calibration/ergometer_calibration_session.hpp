#pragma once
// `fesctl session ergometer-calibration`: the signal calibration of thesis §5.4.1 on the
// virtual motorised ergometer (simulation/ergometer_calibration_trial.hpp). Writes
// summary.json (motor_moment, motor_moment_constant_speed, moment_limits,
// static_compensation, cadence_reference, truth, config), logs/<stage>.csv journalled
// while each run runs, Figs. 5.7-5.10 and report.html.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/ergometer_calibration/ergometer_calibration_config.hpp"
#include "fesctl/simulation/ergometer_calibration_trial.hpp"

namespace fesctl::sessions {

SessionDefinition ergometer_calibration_session();

/// Figs. 5.7-5.10 (svg) and report.html under out_dir; returns the figure paths.
/// Without gnuplot (or plots = false) the report carries the tables only.
std::vector<std::string> write_ergometer_calibration_report(
    const simulation::ErgometerCalibrationResult& result, const ErgometerCalibrationConfig& config,
    const std::string& out_dir, bool plots);

}  // namespace fesctl::sessions
