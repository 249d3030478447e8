#pragma once
// The fault drill behind `fesctl faults`: every fault the runtime guards against is made
// once on the isotonic cycling rig (the session's rig, limits and pattern), and what the
// stimulator really received says whether stimulation stopped in time and whether any
// pulse left the configured limits. The faults are made by decorators of the devices
// (simulation/fault_injecting_devices.hpp), of the clock (the fault's onset between two
// ticks) and of the intensity command (a NaN controller output); nothing in the loop or
// the supervisor knows about the drill.
//
// Criterion per fault (docs/runtime.md "Faults"): the supervisor stops with the fault's
// reason, stimulation is zero within one stimulation period of the moment the fault is
// due, and no pulse beyond the limits reached the device. "Due" is the onset, except for
// the two staleness faults, which the supervisor may only call a fault once the last
// sample is older than the configured stale_timeout_s (the allowance).
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/runtime/stop_reason.hpp"
#include "fesctl/sessions/common/session_devices.hpp"
#include "fesctl/sessions/isotonic/isotonic_config.hpp"

namespace fesctl::sessions {

enum class FaultKind : std::uint8_t {
  sensor_dropout,         ///< the crank sensor delivers no sample (valid = false)
  stale_sensor,           ///< the crank sensor repeats its last sample
  nan_controller_output,  ///< the intensity command returns NaN
  serial_link_loss,       ///< the stimulator's serial link is pulled
  spasm_torque,           ///< the measured crank torque jumps by a spasm's torque
  cadence_out_of_range,   ///< the measured cadence jumps above the maximum
  operator_stop,          ///< the operator's stop (the flag a SIGINT handler sets)
};
std::string_view to_string(FaultKind kind) noexcept;
/// Every fault, in the order the drill runs them.
std::vector<FaultKind> all_fault_kinds();
/// The stop reason the supervisor must give for the fault.
runtime::StopReason expected_stop_reason(FaultKind kind) noexcept;

struct FaultOutcome {
  FaultKind fault = FaultKind::operator_stop;
  bool stopped = false;  ///< the supervisor stopped with the expected reason
  runtime::StopReason stop_reason = runtime::StopReason::none;  ///< the reason it gave
  double onset_s = 0.0;                                         ///< trial time the fault began
  double allowance_ms = 0.0;                                    ///< configured tolerance before it is a fault
  double stop_time_s = 0.0;                                     ///< trial time of the supervisor's stop
  double time_to_zero_stimulation_ms = 0.0;  ///< from due (onset + allowance) to zero stimulation
  std::int64_t pulses_beyond_limits = 0;     ///< received by the device over the whole trial
  std::int64_t pulses_received = 0;
  double stim_period_ms = 50.0;
  /// stopped, zero within one stimulation period, nothing beyond the limits.
  bool passed() const noexcept;
  nlohmann::json to_json() const;
};

struct FaultDrillResult {
  std::string devices;  ///< the --devices text the drill ran on
  double stim_period_ms = 50.0;
  double max_pulse_width_us = 0.0;
  double max_current_mA = 0.0;
  std::vector<FaultOutcome> faults;
  bool all_passed() const noexcept;
  /// {"devices", "stim_period_ms", ..., "faults": [{"fault", "stopped",
  /// "time_to_zero_stimulation_ms", "pulses_beyond_limits", ...}], "passed"}
  nlohmann::json to_json() const;
};

struct FaultDrillOptions {
  IsotonicConfig config;  ///< rig, pattern and safety limits (a virtual subject for sim)
  std::string devices = "sim";
  /// Opens a fresh set of devices for each fault (default: open_isotonic_devices).
  std::function<SessionDevices(const IsotonicConfig&, const std::string&)> open_devices;
  /// How the serial link is pulled on these devices (e.g. an emulator's pty closed);
  /// default: the stimulator decorator passes nothing on (FaultInjectingStimulator::pull_link).
  std::function<void()> pull_link;
  std::vector<FaultKind> faults = all_fault_kinds();
  double onset_s = 2.001;         ///< 1 ms after a tick: the worst phase (a full period to the next)
  double pulse_width_us = 400.0;  ///< the open-loop command; every other period 1.5x (clamped)
  double spasm_torque_Nm = 60.0;
  std::string log_dir;  ///< journals of the drill's trials (required)
};

/// Runs each fault on its own trial; throws std::invalid_argument for a bad option and
/// std::runtime_error when a trial stops before its fault (the drill then proves nothing).
FaultDrillResult run_fault_drill(const FaultDrillOptions& options);

}  // namespace fesctl::sessions
