#pragma once
// The one serialisation of StepInfo: `fesctl model info --json` and the Python package's
// Model.step_info() carry the same keys.
#include <nlohmann/json.hpp>

#include "fesctl/model/step_info.hpp"

namespace fesctl::model {

/// "rise_time_s", "settling_time_s", "overshoot_pct", "undershoot_pct", "peak", "peak_time_s".
nlohmann::json to_json(const StepInfo& info);

}  // namespace fesctl::model
