#include "fesctl/model/step_info_json.hpp"

namespace fesctl::model {

nlohmann::json to_json(const StepInfo& info) {
  return {{"rise_time_s", info.rise_time_s},
          {"settling_time_s", info.settling_time_s},
          {"overshoot_pct", info.overshoot_pct},
          {"undershoot_pct", info.undershoot_pct},
          {"peak", info.peak},
          {"peak_time_s", info.peak_time_s}};
}

}  // namespace fesctl::model
