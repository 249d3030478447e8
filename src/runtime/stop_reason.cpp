#include "fesctl/runtime/stop_reason.hpp"

namespace fesctl::runtime {

std::string_view to_string(StopReason reason) noexcept {
  switch (reason) {
    case StopReason::none: return "none";
    case StopReason::operator_stop: return "operator_stop";
    case StopReason::stale_sensor: return "stale_sensor";
    case StopReason::invalid_sample: return "invalid_sample";
    case StopReason::cadence_out_of_range: return "cadence_out_of_range";
    case StopReason::non_finite_command: return "non_finite_command";
    case StopReason::current_limit: return "current_limit";
    case StopReason::stimulator_fault: return "stimulator_fault";
    case StopReason::ergometer_fault: return "ergometer_fault";
    case StopReason::end_of_test: return "end_of_test";
    case StopReason::spasm_torque:
      return "spasm_torque";
  }
  return "unknown";
}

}  // namespace fesctl::runtime
