#include "fesctl/runtime/safety_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace fesctl::runtime {

namespace {
void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(fmt::format("SafetyLimits.{} = {} is invalid: {}", field, value, rule));
  }
}
}  // namespace

void SafetyLimits::validate() const {
  require(std::isfinite(max_pulse_width_us) && max_pulse_width_us > 0.0 &&
              max_pulse_width_us <= 1000.0,
          "max_pulse_width_us", max_pulse_width_us, "must be in (0, 1000] us");
  require(std::isfinite(max_current_mA) && max_current_mA > 0.0 && max_current_mA <= 150.0,
          "max_current_mA", max_current_mA, "must be in (0, 150] mA");
  require(std::isfinite(min_frequency_Hz) && min_frequency_Hz > 0.0, "min_frequency_Hz",
          min_frequency_Hz, "must be > 0");
  require(std::isfinite(max_frequency_Hz) && max_frequency_Hz >= min_frequency_Hz &&
              max_frequency_Hz <= 100.0,
          "max_frequency_Hz", max_frequency_Hz, "must be in [min_frequency_Hz, 100]");
  require(std::isfinite(stale_timeout_s) && stale_timeout_s > 0.0, "stale_timeout_s",
          stale_timeout_s, "must be > 0");
  require(std::isfinite(min_cadence_rpm) && min_cadence_rpm >= 0.0, "min_cadence_rpm",
          min_cadence_rpm, "must be >= 0");
  require(std::isfinite(max_cadence_rpm) && max_cadence_rpm > min_cadence_rpm,
          "max_cadence_rpm", max_cadence_rpm, "must be > min_cadence_rpm");
  require(std::isfinite(max_torque_Nm) && max_torque_Nm > 0.0, "max_torque_Nm", max_torque_Nm,
          "must be > 0 N m");
}

SafetySupervisor::SafetySupervisor(const SafetyLimits& limits) : limits_(limits) {
  limits_.validate();
}

void SafetySupervisor::check_configuration(const devices::ChannelListConfig& config,
                                           std::span<const double> currents_mA) const {
  if (!(config.main_period_ms > 0.0) || !std::isfinite(config.main_period_ms)) {
    throw std::invalid_argument(
        fmt::format("main_period_ms = {} is invalid: must be > 0", config.main_period_ms));
  }
  const double f_Hz = 1000.0 / config.main_period_ms;
  if (f_Hz < limits_.min_frequency_Hz || f_Hz > limits_.max_frequency_Hz) {
    throw std::invalid_argument(fmt::format(
        "stimulation frequency {} Hz (main_period_ms = {}) is outside the limits [{}, {}] Hz",
        f_Hz, config.main_period_ms, limits_.min_frequency_Hz, limits_.max_frequency_Hz));
  }
  for (std::size_t ch = 0; ch < config.active.size(); ++ch) {
    if (!config.active[ch]) continue;
    if (ch >= currents_mA.size()) {
      throw std::invalid_argument(fmt::format("channel {} is active but has no current", ch));
    }
    const double I = currents_mA[ch];
    if (!std::isfinite(I) || I < 0.0 || I > limits_.max_current_mA) {
      throw std::invalid_argument(fmt::format(
          "channel {} current = {} mA is outside [0, {}] mA", ch, I, limits_.max_current_mA));
    }
  }
}

void SafetySupervisor::trip(StopReason reason, double t_s, double value, std::string_view detail) noexcept {
  bool seen = false;
  for (int i = 0; i < event_count_; ++i) seen = seen || events_[i].reason == reason;
  if (!seen && event_count_ < kMaxEvents) {
    StopEvent& e = events_[event_count_++];
    e = StopEvent{t_s, reason, value, {}};
    const std::size_t n = std::min(detail.size(), e.detail_text.size() - 1);  // fixed buffer: no allocation
    std::copy_n(detail.data(), n, e.detail_text.data());
    e.detail_text[n] = '\0';
  }
  if (!stopped_) {
    stopped_ = true;
    stop_reason_ = reason;
    stop_time_s_ = t_s;
  }
}

void SafetySupervisor::check_sample(const devices::CrankSample& sample, double t_s) noexcept {
  if (!have_sample_) {  // the stale timer starts with the first supervised tick
    have_sample_ = true;
    last_sequence_ = sample.sequence;
    last_fresh_t_s_ = t_s;
  } else if (sample.valid && sample.sequence != last_sequence_) {
    last_sequence_ = sample.sequence;
    last_fresh_t_s_ = t_s;
  }
  const double age_s = t_s - last_fresh_t_s_;
  if (age_s > limits_.stale_timeout_s) trip(StopReason::stale_sensor, t_s, age_s);
  if (!sample.valid) return;  // nothing more to judge in a sample that is not there

  if (!std::isfinite(sample.angle_rad) || !std::isfinite(sample.cadence_rpm) ||
      !std::isfinite(sample.torque_Nm) || !std::isfinite(sample.power_W)) {
    trip(StopReason::invalid_sample, t_s, sample.cadence_rpm);
    return;
  }
  // Above the range always trips; below it only once the cadence has been in range (the
  // crank may start from rest).
  if (std::abs(sample.torque_Nm) > limits_.max_torque_Nm) {
    trip(StopReason::spasm_torque, t_s, sample.torque_Nm);
  }
  const double v = sample.cadence_rpm;
  const bool above = v > limits_.max_cadence_rpm;
  const bool below = v < limits_.min_cadence_rpm;
  if (above || (below && cadence_armed_)) {
    trip(StopReason::cadence_out_of_range, t_s, v);
  } else if (!below) {
    cadence_armed_ = true;
  }
}

void SafetySupervisor::check_devices(const devices::StimulatorStatus& stimulator,
                                     bool ergometer_faulted, double t_s) noexcept {
  if (stimulator.fault != devices::StimulatorFault::none) {
    trip(StopReason::stimulator_fault, t_s, static_cast<double>(stimulator.fault), stimulator.detail());
  }
  if (ergometer_faulted) trip(StopReason::ergometer_fault, t_s, 1.0);
}

void SafetySupervisor::request_stop(StopReason reason, double t_s, double value) noexcept {
  trip(reason == StopReason::none ? StopReason::operator_stop : reason, t_s, value);
}

double SafetySupervisor::limit_command(double pulse_width_us, double t_s) noexcept {
  if (!std::isfinite(pulse_width_us)) trip(StopReason::non_finite_command, t_s, pulse_width_us);
  if (stopped_) return 0.0;
  if (pulse_width_us < 0.0) return 0.0;
  if (pulse_width_us > limits_.max_pulse_width_us) {
    ++clamp_count_;
    return limits_.max_pulse_width_us;
  }
  return pulse_width_us;
}

void SafetySupervisor::limit_pulses(std::span<devices::ChannelPulse> pulses, double t_s) noexcept {
  for (const devices::ChannelPulse& p : pulses) {
    if (!std::isfinite(p.current_mA) || p.current_mA > limits_.max_current_mA) {
      trip(StopReason::current_limit, t_s, p.current_mA);
    }
    if (!std::isfinite(p.pulse_width_us)) trip(StopReason::non_finite_command, t_s, p.pulse_width_us);
  }
  for (devices::ChannelPulse& p : pulses) {
    if (stopped_) {
      p.pulse_width_us = 0.0;
      continue;
    }
    if (p.pulse_width_us < 0.0) p.pulse_width_us = 0.0;
    if (p.pulse_width_us > limits_.max_pulse_width_us) {
      p.pulse_width_us = limits_.max_pulse_width_us;
      ++clamp_count_;
    }
    if (p.current_mA < 0.0) p.current_mA = 0.0;
  }
}

}  // namespace fesctl::runtime
