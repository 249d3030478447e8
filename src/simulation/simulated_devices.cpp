#include "fesctl/simulation/simulated_devices.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fesctl::simulation {

SimulatedStimulator::SimulatedStimulator(SimulatedWorld& world, SimulatedStimulatorLimits limits)
    : world_(world), limits_(limits) {}

void SimulatedStimulator::start(const devices::ChannelListConfig& config) {
  bool any = false;
  for (bool a : config.active) any = any || a;
  if (!any) throw std::runtime_error("simulated stimulator: channel list has no active channel");
  if (!(config.main_period_ms >= 8.0 && config.main_period_ms <= 1024.0)) {
    throw std::runtime_error("simulated stimulator: main_period_ms = " +
                             std::to_string(config.main_period_ms) + " outside 8..1024 ms");
  }
  config_ = config;
  status_.running = true;
  status_.fault = devices::StimulatorFault::none;
  world_.clear_pulses();
}

void SimulatedStimulator::update(std::span<const devices::ChannelPulse> pulses) noexcept {
  if (!status_.running) {
    ++status_.errors;  // an update to a stopped device is refused
    return;
  }
  masked_.fill(devices::ChannelPulse{});
  for (std::size_t ch = 0; ch < pulses.size() && ch < masked_.size(); ++ch) {
    if (!config_.active[ch]) continue;
    const devices::ChannelPulse& p = pulses[ch];
    if (!(p.current_mA >= 0.0 && p.current_mA <= limits_.max_current_mA) ||
        !(p.pulse_width_us >= 0.0 && p.pulse_width_us <= limits_.max_pulse_width_us)) {
      inject_fault(devices::StimulatorFault::limit_violation);
      return;
    }
    masked_[ch] = p;
  }
  world_.set_pulses(masked_);
  ++status_.updates_sent;
}

void SimulatedStimulator::stop() noexcept {
  world_.clear_pulses();
  status_.running = false;
}

void SimulatedStimulator::inject_fault(devices::StimulatorFault fault) noexcept {
  status_.fault = fault;
  ++status_.errors;
  stop();
}

devices::CrankSample SimulatedErgometer::read() noexcept {
  if (frozen_) {
    devices::CrankSample s = last_;
    return s;  // the same sequence number: the supervisor sees a stale sensor
  }
  const plants::VirtualCyclist& c = world_.cyclist();
  devices::CrankSample s;
  s.t_s = world_.time_s();
  s.angle_rad = c.crank_angle_rad();
  s.cadence_rpm = c.cadence_rpm();
  s.torque_Nm = c.active_torque_Nm();
  s.power_W = c.trainer_power_W();
  s.valid = true;
  s.sequence = world_.sample_sequence();
  if (nan_) s.cadence_rpm = std::numeric_limits<double>::quiet_NaN();
  last_ = s;
  return s;
}

void SimulatedErgometer::set_resistance(double level) noexcept {
  if (!std::isfinite(level) || level < 0.0) {
    faulted_ = true;  // the trainer cannot do it; never pass nonsense to the model
    return;
  }
  world_.cyclist().set_resistance(level);
}

void SimulatedErgometer::set_mode(devices::ErgometerMode mode) noexcept {
  if (mode != devices::ErgometerMode::isotonic) faulted_ = true;
}

void SimulatedIntensityDial::set(double intensity) noexcept {
  intensity_ = std::isnan(intensity) ? 0.0 : std::clamp(intensity, 0.0, 1.0);
}

}  // namespace fesctl::simulation
