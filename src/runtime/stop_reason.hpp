#pragma once
// Why stimulation was stopped. Every reason the supervisor sees is recorded (with the time
// and the offending value); the first one latches the stop.
#include <cstdint>
#include <string_view>

namespace fesctl::runtime {

enum class StopReason : std::uint8_t {
  none = 0,
  operator_stop,         ///< the operator (or the session) asked to stop
  stale_sensor,          ///< no new crank sample for longer than the stale timeout
  invalid_sample,        ///< NaN/Inf in the crank sample, or the sensor flagged it invalid
  cadence_out_of_range,  ///< cadence outside [min, max] once it had been inside
  non_finite_command,    ///< the controller produced NaN/Inf
  current_limit,         ///< a channel current above the configured maximum
  stimulator_fault,      ///< the stimulator latched a fault (link lost, device error, ...)
  ergometer_fault,       ///< the trainer/ergometer reported a fault
  end_of_test,           ///< normal end of a test (recorded, not a fault)
  spasm_torque,          ///< crank torque beyond the limit: a spasm (appended: codes are logged)
};

std::string_view to_string(StopReason reason) noexcept;

/// True for reasons that mean something went wrong (everything but none/end_of_test).
constexpr bool is_fault(StopReason reason) noexcept {
  return reason != StopReason::none && reason != StopReason::end_of_test;
}

}  // namespace fesctl::runtime
