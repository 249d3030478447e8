#include "fesctl/runtime/cadence_loop.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/base/realtime_thread.hpp"

namespace fesctl::runtime {

namespace {
// Row layout (channel_names()): fixed signals first, then the pulse width per channel.
enum Column : std::size_t {
  kT = 0,
  kAngle,
  kCadence,
  kReference,
  kCommand,
  kPulseWidth,
  kResistance,
  kPower,
  kTorque,
  kStopped,
  kComputeUs,
  kFixedColumns,
};
}  // namespace

void LoopOptions::validate() const {
  if (!(stim_period_s > 0.0) || !std::isfinite(stim_period_s)) {
    throw std::invalid_argument(fmt::format("LoopOptions.stim_period_s = {} must be > 0", stim_period_s));
  }
  if (controller_every < 1) {
    throw std::invalid_argument(
        fmt::format("LoopOptions.controller_every = {} must be >= 1", controller_every));
  }
  if (channel_count < 1 || channel_count > devices::kMaxStimChannels) {
    throw std::invalid_argument(fmt::format("LoopOptions.channel_count = {} must be in [1, {}]",
                                            channel_count, devices::kMaxStimChannels));
  }
  if (realtime_priority < 0 || realtime_priority > 99) {
    throw std::invalid_argument(
        fmt::format("LoopOptions.realtime_priority = {} must be in [0, 99]", realtime_priority));
  }
}

CadenceLoop::CadenceLoop(LoopDevices devices, Clock& clock, PulsePattern& pattern,
                         LoopOptions options)
    : devices_(devices), clock_(clock), pattern_(pattern), options_(options) {
  options_.validate();
  pulses_.resize(static_cast<std::size_t>(options_.channel_count));
  row_.resize(kFixedColumns + pulses_.size());
}

std::vector<std::string> CadenceLoop::channel_names(int channel_count) {
  std::vector<std::string> names = {"t_s",          "angle_rad",   "cadence_rpm",
                                    "reference_rpm", "command_us",  "pulse_width_us",
                                    "resistance",   "power_W",     "torque_Nm",
                                    "stopped",      "compute_us"};
  for (int ch = 0; ch < channel_count; ++ch) names.push_back(fmt::format("pw_ch{}_us", ch));
  return names;
}

void CadenceLoop::begin(double t0_s, TimingStatistics& timing) noexcept {
  t0_s_ = t0_s;
  k_ = 0;
  next_controller_k_ = 0;
  w_us_ = 0.0;
  revolutions_ = 0;
  timing_ = &timing;
  resistance_set_ = false;
  operator_stop_.store(false);
}

bool CadenceLoop::tick(TrialProgram& test, SafetySupervisor& supervisor,
                       SignalRecorder* recorder) noexcept {
  double deadline_s = t0_s_ + static_cast<double>(k_) * options_.stim_period_s;
  clock_.sleep_until(deadline_s);
  const double lateness_s = clock_.simulated() ? 0.0 : clock_.now_s() - deadline_s;
  // Missed-tick policy (header): a whole period or more late -> skip to the latest boundary.
  if (lateness_s >= options_.stim_period_s) {
    const auto missed = static_cast<std::int64_t>(std::floor(lateness_s / options_.stim_period_s));
    k_ += missed;
    deadline_s = t0_s_ + static_cast<double>(k_) * options_.stim_period_s;
    if (timing_ != nullptr) timing_->add_missed(missed);
  }
  const auto work_start = std::chrono::steady_clock::now();
  const double t = deadline_s - t0_s_;

  // 2. sense, 3. supervise
  const devices::CrankSample sample = devices_.ergometer.read();
  supervisor.check_sample(sample, t);
  supervisor.check_devices(devices_.stimulator.status(), devices_.ergometer.faulted(), t);
  if (operator_stop_.load() || (options_.stop_flag != nullptr && options_.stop_flag->load())) {
    supervisor.request_stop(StopReason::operator_stop, t);
  }
  const bool finished = t >= test.duration_s - 1e-9;
  if (finished) supervisor.request_stop(StopReason::end_of_test, t);

  // 4. controller rate: a multiple of the base tick, or once per crank revolution (the
  // angle wraps forward: it drops by more than half a turn from one tick to the next)
  const double r = test.reference_rpm.value_at(t);
  const bool revolution = k_ > 0 && sample.valid && last_angle_rad_ - sample.angle_rad > M_PI;
  if (revolution) ++revolutions_;
  if (sample.valid) last_angle_rad_ = sample.angle_rad;
  // Every controller_every-th tick: the first tick at or past each controller period (a
  // skipped tick does not skip the controller).
  const bool controller_due = options_.controller_trigger == ControllerTrigger::each_revolution
                                  ? (k_ == 0 || revolution)
                                  : k_ >= next_controller_k_;
  if (controller_due) {
    next_controller_k_ = (k_ / options_.controller_every + 1) * options_.controller_every;
  }
  if (controller_due) {
    CommandInputs in;
    in.t_s = t;
    in.reference_rpm = r;
    in.cadence_rpm = sample.cadence_rpm;
    in.angle_rad = sample.angle_rad;
    in.torque_Nm = sample.torque_Nm;
    in.power_W = sample.power_W;
    in.revolutions = revolutions_;
    in.dial = devices_.dial != nullptr ? devices_.dial->intensity() : 0.0;
    const double wanted_us = test.command.pulse_width_us(in);
    w_us_ = supervisor.limit_command(wanted_us, t);
    test.command.applied(w_us_);
    row_[kCommand] = wanted_us;
  }

  // 5. pattern decision at the stimulation rate, final limits, send
  pattern_.decide(sample.angle_rad, sample.cadence_rpm, w_us_, pulses_);
  supervisor.limit_pulses(pulses_, t);
  if (supervisor.stopped()) {
    devices_.stimulator.stop();
  } else {
    devices_.stimulator.update(pulses_);
  }

  // 6. trainer resistance
  const double resistance = test.resistance.value_at(t);
  if (!resistance_set_ || resistance != last_resistance_) {
    devices_.ergometer.set_resistance(resistance);
    last_resistance_ = resistance;
    resistance_set_ = true;
  }

  // 7. record and time
  const double compute_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - work_start).count();
  if (recorder != nullptr) {
    row_[kT] = t;
    row_[kAngle] = sample.angle_rad;
    row_[kCadence] = sample.cadence_rpm;
    row_[kReference] = r;
    row_[kPulseWidth] = supervisor.stopped() ? 0.0 : w_us_;
    row_[kResistance] = resistance;
    row_[kPower] = sample.power_W;
    row_[kTorque] = sample.torque_Nm;
    row_[kStopped] = supervisor.stopped() ? static_cast<double>(supervisor.stop_reason()) : 0.0;
    row_[kComputeUs] = compute_s * 1e6;
    for (std::size_t ch = 0; ch < pulses_.size(); ++ch) {
      row_[kFixedColumns + ch] = pulses_[ch].pulse_width_us;
    }
    recorder->append(row_);
  }
  if (timing_ != nullptr) timing_->add_tick(lateness_s, compute_s);
  ++k_;
  return !supervisor.stopped();
}

LoopResult CadenceLoop::run(TrialProgram& test, SafetySupervisor& supervisor,
                            const devices::ChannelListConfig& config,
                            std::span<const double> currents_mA, SignalRecorder* recorder) {
  if (!(test.duration_s > 0.0) || !std::isfinite(test.duration_s)) {
    throw std::invalid_argument(fmt::format("test duration_s = {} must be > 0", test.duration_s));
  }
  const double config_period_s = config.main_period_ms / 1000.0;
  if (std::abs(config_period_s - options_.stim_period_s) > 1e-9) {
    throw std::invalid_argument(fmt::format(
        "channel list main_period_ms = {} does not match the loop's stim_period_s = {}",
        config.main_period_ms, options_.stim_period_s));
  }
  supervisor.check_configuration(config, currents_mA);
  LoopResult result;
  result.timing = TimingStatistics(options_.stim_period_s);
  devices_.stimulator.start(config);
  {
    // Real-time priority only for the ticks; the simulated clock needs none.
    const base::ScopedRealtime realtime(clock_.simulated() ? 0 : options_.realtime_priority);
    result.realtime = realtime.active();
    begin(clock_.now_s(), result.timing);
    while (tick(test, supervisor, recorder)) {}
  }
  devices_.stimulator.stop();
  result.ticks = k_ - result.timing.missed_ticks();  // ticks run (skipped ones excluded)
  result.duration_s = static_cast<double>(k_ - 1) * options_.stim_period_s;
  result.stop_reason = supervisor.stop_reason();
  result.stop_time_s = supervisor.stop_time_s();
  const auto events = supervisor.events();
  result.stop_events.assign(events.begin(), events.end());
  result.clamp_count = supervisor.clamp_count();
  return result;
}

}  // namespace fesctl::runtime
