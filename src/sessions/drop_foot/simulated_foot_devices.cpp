#include "fesctl/sessions/drop_foot/simulated_foot_devices.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::sessions {

SimulatedFootWorld::SimulatedFootWorld(const plants::FootParameters& parameters)
    : foot_(parameters), Ts_s_(parameters.Ts_s) {}

void SimulatedFootWorld::begin_stride() {
  // A stride that diverged leaves NaN in the foot; the next one would stop at once with a
  // bare invalid_sample at 0 s. It is refused instead, saying why.
  if (!foot_.state_finite()) {
    throw std::runtime_error(fmt::format(
        "the virtual foot's state is no longer finite after the previous stride (angle = {}, fatigue = {}): "
        "it diverged, and no further stride is run on it",
        foot_.angle(), foot_.fatigue()));
  }
  foot_.begin_stride();
  stride_start_ = foot_;
}

void SimulatedFootWorld::advance_to(double t_s) noexcept {
  const long target = std::lround(t_s / Ts_s_);
  while (steps_ < target) {
    measured_ = foot_.step(pulse_width_us_ / kFootFullScalePulseWidthUs);
    ++steps_;
  }
}

void SimulatedFootStimulator::start(const devices::ChannelListConfig&) {
  status_ = {};
  status_.running = true;
  world_.set_pulse_width_us(0.0);
}

void SimulatedFootStimulator::update(std::span<const devices::ChannelPulse> pulses) noexcept {
  world_.set_pulse_width_us(pulses.empty() ? 0.0 : pulses[0].pulse_width_us);
  ++status_.updates_sent;
}

void SimulatedFootStimulator::stop() noexcept {
  world_.set_pulse_width_us(0.0);
  status_.running = false;
}

devices::CrankSample SimulatedFootPitchSensor::read() noexcept {
  devices::CrankSample s;
  s.t_s = world_.time_s();
  s.angle_rad = world_.last_measurement();
  s.valid = true;
  s.sequence = static_cast<std::uint32_t>(world_.steps());
  return s;
}

void SimulatedCalibratedFootStimulator::start(const devices::ChannelListConfig&) {
  status_ = {};
  status_.running = true;
  world_.set_pulse_width_us(0.0);
}

void SimulatedCalibratedFootStimulator::update(std::span<const devices::ChannelPulse> pulses) noexcept {
  last_us_ = pulses.empty() ? 0.0 : pulses[0].pulse_width_us;
  last_mA_ = pulses.empty() ? 0.0 : pulses[0].current_mA;
  const double u = last_us_ > 0.0 && last_mA_ > 0.0 ? (last_us_ - min_us_) / span_us_ : 0.0;
  world_.set_pulse_width_us(u * kFootFullScalePulseWidthUs);
  ++status_.updates_sent;
}

void SimulatedCalibratedFootStimulator::stop() noexcept {
  world_.set_pulse_width_us(0.0);
  status_.running = false;
}

devices::PitchSample SimulatedFootImu::read() noexcept {
  devices::PitchSample s;
  s.t_s = world_.time_s();
  s.pitch_deg = min_deg_ + world_.last_measurement() * span_deg_;
  s.valid = true;
  s.sequence = static_cast<std::uint32_t>(world_.steps());
  return s;
}

}  // namespace fesctl::sessions
