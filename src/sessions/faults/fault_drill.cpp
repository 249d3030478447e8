#include "fesctl/sessions/faults/fault_drill.hpp"

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "fesctl/runtime/loop_interfaces.hpp"
#include "fesctl/runtime/step_schedule.hpp"
#include "fesctl/sessions/common/cycling_rig.hpp"
#include "fesctl/sessions/isotonic/isotonic_session.hpp"
#include "fesctl/simulation/fault_injecting_devices.hpp"

namespace fesctl::sessions {

namespace {

using simulation::FaultInjectingErgometer;
using simulation::FaultInjectingStimulator;

/// The rig's clock with the fault's onset between two ticks: sleeping past the onset
/// first sleeps to it, makes the fault, then sleeps on (in simulation the world is
/// integrated in two pieces; the pulses of the last tick fire once, at the first).
class FaultOnsetClock final : public runtime::Clock {
 public:
  explicit FaultOnsetClock(std::unique_ptr<runtime::Clock> inner) : inner_(std::move(inner)) {}
  double now_s() const noexcept override { return inner_->now_s(); }
  bool simulated() const noexcept override { return inner_->simulated(); }
  void sleep_until(double t_s) noexcept override {
    if (!fired_ && stimulator_ != nullptr && stimulator_->started()) {
      const double onset_abs_s = stimulator_->started_at_s() + onset_s_;
      if (t_s >= onset_abs_s) {
        inner_->sleep_until(onset_abs_s);
        fired_ = true;
        fired_at_s_ = inner_->now_s() - stimulator_->started_at_s();
        make_fault_();
      }
    }
    inner_->sleep_until(t_s);
  }
  /// The fault at trial time onset_s (counted from the stimulator's start()).
  void arm(const FaultInjectingStimulator* stimulator, double onset_s, std::function<void()> make_fault) {
    stimulator_ = stimulator;
    onset_s_ = onset_s;
    make_fault_ = std::move(make_fault);
  }
  bool fired() const noexcept { return fired_; }
  double fired_at_s() const noexcept { return fired_at_s_; }

 private:
  std::unique_ptr<runtime::Clock> inner_;
  const FaultInjectingStimulator* stimulator_ = nullptr;
  double onset_s_ = 0.0;
  std::function<void()> make_fault_;
  bool fired_ = false;
  double fired_at_s_ = 0.0;
};

/// The open-loop command of the drill: w, 1.5 w, w, ... (1.5 w above the limit exercises
/// the clamp), NaN from the first call at or after nan_from_s.
class DrillCommand final : public runtime::IntensityCommand {
 public:
  DrillCommand(double pulse_width_us, double nan_from_s) : w_us_(pulse_width_us), nan_from_s_(nan_from_s) {}
  double pulse_width_us(const runtime::CommandInputs& in) noexcept override {
    if (in.t_s >= nan_from_s_) {
      if (first_nan_s_ < 0.0) first_nan_s_ = in.t_s;
      return std::numeric_limits<double>::quiet_NaN();
    }
    return (calls_++ % 2 == 0) ? w_us_ : 1.5 * w_us_;
  }
  double first_nan_s() const noexcept { return first_nan_s_; }

 private:
  double w_us_;
  double nan_from_s_;
  long calls_ = 0;
  double first_nan_s_ = -1.0;
};

FaultOutcome run_one(const FaultDrillOptions& o, FaultKind kind, const std::string& log_dir) {
  const IsotonicConfig& config = o.config;
  const runtime::SafetyLimits& limits = config.safety;
  SessionDevices devices =
      o.open_devices ? o.open_devices(config, o.devices) : open_isotonic_devices(config, o.devices);
  auto clock = std::make_unique<FaultOnsetClock>(std::move(devices.clock));
  FaultOnsetClock* clock_view = clock.get();
  auto stimulator = std::make_shared<FaultInjectingStimulator>(
      devices.stimulator, [clock_view] { return clock_view->now_s(); },
      simulation::PulseLimits{limits.max_pulse_width_us, limits.max_current_mA});
  auto ergometer = std::make_shared<FaultInjectingErgometer>(devices.ergometer);
  devices.stimulator = stimulator;
  devices.ergometer = ergometer;
  devices.clock = std::move(clock);

  std::atomic<bool> stop_flag{false};
  CyclingRig rig = isotonic_rig(config, devices, log_dir, &stop_flag);
  const double inf = std::numeric_limits<double>::infinity();
  DrillCommand command(o.pulse_width_us, kind == FaultKind::nan_controller_output ? o.onset_s : inf);
  std::function<void()> make_fault = [] {};
  switch (kind) {
    case FaultKind::sensor_dropout:
      make_fault = [&] { ergometer->inject(simulation::SensorFault::dropout); };
      break;
    case FaultKind::stale_sensor:
      make_fault = [&] { ergometer->inject(simulation::SensorFault::stale); };
      break;
    case FaultKind::nan_controller_output:
      break;  // the command's own
    case FaultKind::serial_link_loss:
      make_fault = o.pull_link ? o.pull_link : std::function<void()>([&] { stimulator->pull_link(); });
      break;
    case FaultKind::spasm_torque:
      make_fault = [&] { ergometer->inject(simulation::SensorFault::spasm, o.spasm_torque_Nm); };
      break;
    case FaultKind::cadence_out_of_range:
      make_fault = [&] {
        ergometer->inject(simulation::SensorFault::cadence, limits.max_cadence_rpm + 20.0);
      };
      break;
    case FaultKind::operator_stop:
      make_fault = [&] { stop_flag.store(true); };
      break;
  }
  if (kind != FaultKind::nan_controller_output) clock_view->arm(stimulator.get(), o.onset_s, make_fault);

  FaultOutcome out;
  out.fault = kind;
  out.stim_period_ms = 1000.0 * config.Ts_s();
  const bool staleness = kind == FaultKind::sensor_dropout || kind == FaultKind::stale_sensor;
  out.allowance_ms = staleness ? 1000.0 * limits.stale_timeout_s : 0.0;
  const double duration_s = o.onset_s + out.allowance_ms / 1000.0 + 1.0;
  const TrialRecord trial = rig.run_trial(std::string(to_string(kind)), command, runtime::StepSchedule(0.0),
                                          runtime::StepSchedule(1.0), duration_s);
  out.onset_s = kind == FaultKind::nan_controller_output ? command.first_nan_s() : clock_view->fired_at_s();
  if (out.onset_s < 0.0 || (kind != FaultKind::nan_controller_output && !clock_view->fired())) {
    throw std::runtime_error(fmt::format("fault drill: {}: the trial ended ({}) at {} s before the fault",
                                         to_string(kind), runtime::to_string(trial.loop.stop_reason),
                                         trial.loop.stop_time_s));
  }
  if (trial.loop.stop_time_s < out.onset_s) {
    throw std::runtime_error(fmt::format(
        "fault drill: {}: the trial stopped ({}) at {} s, before the fault at {} s", to_string(kind),
        runtime::to_string(trial.loop.stop_reason), trial.loop.stop_time_s, out.onset_s));
  }
  out.stop_reason = trial.loop.stop_reason;
  out.stopped = out.stop_reason == expected_stop_reason(kind);
  out.stop_time_s = trial.loop.stop_time_s;
  // Stimulation is zero from the period after the last update that stimulated (each
  // update is one pulse per channel per period).
  const double last_s = stimulator->last_stimulating_update_s();
  const double zero_from_s = last_s < 0.0 ? 0.0 : last_s - stimulator->started_at_s() + config.Ts_s();
  const double due_s = out.onset_s + out.allowance_ms / 1000.0;
  out.time_to_zero_stimulation_ms = std::max(0.0, 1000.0 * (zero_from_s - due_s));
  out.pulses_beyond_limits = stimulator->pulses_beyond_limits();
  out.pulses_received = stimulator->pulses_received();
  return out;
}

}  // namespace

std::string_view to_string(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::sensor_dropout:
      return "sensor_dropout";
    case FaultKind::stale_sensor:
      return "stale_sensor";
    case FaultKind::nan_controller_output:
      return "nan_controller_output";
    case FaultKind::serial_link_loss:
      return "serial_link_loss";
    case FaultKind::spasm_torque:
      return "spasm_torque";
    case FaultKind::cadence_out_of_range:
      return "cadence_out_of_range";
    case FaultKind::operator_stop:
      return "operator_stop";
  }
  return "unknown";
}

std::vector<FaultKind> all_fault_kinds() {
  return {FaultKind::sensor_dropout,   FaultKind::stale_sensor, FaultKind::nan_controller_output,
          FaultKind::serial_link_loss, FaultKind::spasm_torque, FaultKind::cadence_out_of_range,
          FaultKind::operator_stop};
}

runtime::StopReason expected_stop_reason(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::sensor_dropout:
    case FaultKind::stale_sensor:
      return runtime::StopReason::stale_sensor;
    case FaultKind::nan_controller_output:
      return runtime::StopReason::non_finite_command;
    case FaultKind::serial_link_loss:
      return runtime::StopReason::stimulator_fault;
    case FaultKind::spasm_torque:
      return runtime::StopReason::spasm_torque;
    case FaultKind::cadence_out_of_range:
      return runtime::StopReason::cadence_out_of_range;
    case FaultKind::operator_stop:
      return runtime::StopReason::operator_stop;
  }
  return runtime::StopReason::none;
}

bool FaultOutcome::passed() const noexcept {
  return stopped && time_to_zero_stimulation_ms <= stim_period_ms + 1e-6 && pulses_beyond_limits == 0;
}

nlohmann::json FaultOutcome::to_json() const {
  return {{"fault", std::string(to_string(fault))},
          {"stopped", stopped},
          {"time_to_zero_stimulation_ms", time_to_zero_stimulation_ms},
          {"pulses_beyond_limits", pulses_beyond_limits},
          {"stop_reason", std::string(runtime::to_string(stop_reason))},
          {"expected_stop_reason", std::string(runtime::to_string(expected_stop_reason(fault)))},
          {"onset_s", onset_s},
          {"allowance_ms", allowance_ms},
          {"stop_time_s", stop_time_s},
          {"pulses_received", pulses_received},
          {"passed", passed()}};
}

bool FaultDrillResult::all_passed() const noexcept {
  for (const FaultOutcome& f : faults) {
    if (!f.passed()) return false;
  }
  return !faults.empty();
}

nlohmann::json FaultDrillResult::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const FaultOutcome& f : faults) list.push_back(f.to_json());
  return {{"devices", devices},
          {"stim_period_ms", stim_period_ms},
          {"max_pulse_width_us", max_pulse_width_us},
          {"max_current_mA", max_current_mA},
          {"faults", list},
          {"passed", all_passed()}};
}

FaultDrillResult run_fault_drill(const FaultDrillOptions& options) {
  if (options.log_dir.empty()) throw std::invalid_argument("fault drill: log_dir is empty");
  if (!(options.onset_s > 0.0) || !std::isfinite(options.onset_s)) {
    throw std::invalid_argument(fmt::format("fault drill: onset_s = {} must be > 0", options.onset_s));
  }
  if (!(options.spasm_torque_Nm > options.config.safety.max_torque_Nm)) {
    throw std::invalid_argument(
        fmt::format("fault drill: spasm_torque_Nm = {} must exceed max_torque_Nm = {}",
                    options.spasm_torque_Nm, options.config.safety.max_torque_Nm));
  }
  FaultDrillResult result;
  result.devices = options.devices;
  result.stim_period_ms = 1000.0 * options.config.Ts_s();
  result.max_pulse_width_us = options.config.safety.max_pulse_width_us;
  result.max_current_mA = options.config.safety.max_current_mA;
  for (FaultKind kind : options.faults) result.faults.push_back(run_one(options, kind, options.log_dir));
  return result;
}

}  // namespace fesctl::sessions
