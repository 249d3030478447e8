#pragma once
// Fault-injecting decorators of any stimulator and crank sensor (simulated, emulated or
// hardware): the faults the safety supervisor guards against are made here, outside the
// devices and the loop, so that production code holds no test switches. `fesctl faults`
// (sessions/faults/fault_drill.hpp) and its tests wrap the rig's devices with them.
//
// FaultInjectingStimulator also witnesses what the device really received: every pulse
// that reached it is checked against the configured limits, and the time of the last
// pulse that stimulated is kept, so a drill can say how long stimulation lasted after a
// fault from the device's side of the link, not from the loop's intentions.
//
// Real-time contract as for the devices they wrap: update(), stop(), read() allocate and
// throw nothing.
#include <cstdint>
#include <functional>
#include <memory>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/stimulator.hpp"

namespace fesctl::simulation {

/// The limits a received pulse is checked against (the session's safety limits).
struct PulseLimits {
  double max_pulse_width_us = 500.0;
  double max_current_mA = 120.0;
};

class FaultInjectingStimulator final : public devices::Stimulator {
 public:
  /// `now_s` is the rig's clock (the times of received pulses are taken from it).
  FaultInjectingStimulator(std::shared_ptr<devices::Stimulator> inner, std::function<double()> now_s,
                           PulseLimits limits);
  void start(const devices::ChannelListConfig& config) override;
  /// Forwarded unless the link is pulled; a forwarded pulse is witnessed.
  void update(std::span<const devices::ChannelPulse> pulses) noexcept override;
  /// Forwarded unless the link is pulled (a stop cannot cross a pulled cable either).
  void stop() noexcept override;
  /// The inner status; link_lost once the link is pulled (the port's writes fail).
  devices::StimulatorStatus status() const noexcept override;
  double delivery_latency_s(const devices::ChannelListConfig& config) const noexcept override {
    return inner_->delivery_latency_s(config);
  }

  /// Serial link loss: from now on nothing reaches the device.
  void pull_link() noexcept { link_pulled_ = true; }

  bool started() const noexcept { return started_; }
  /// Clock time of start() (the trial's t = 0).
  double started_at_s() const noexcept { return started_at_s_; }
  /// Clock time of the last update() that reached the device with a pulse that
  /// stimulates (width > 0 and current > 0 on an active channel); < 0 when none did.
  double last_stimulating_update_s() const noexcept { return last_stimulating_s_; }
  /// Pulses on active channels that reached the device beyond the limits (or not finite).
  std::int64_t pulses_beyond_limits() const noexcept { return beyond_limits_; }
  /// Pulses on active channels that reached the device.
  std::int64_t pulses_received() const noexcept { return received_; }

 private:
  std::shared_ptr<devices::Stimulator> inner_;
  std::function<double()> now_s_;
  PulseLimits limits_;
  devices::ChannelListConfig config_{};
  bool link_pulled_ = false;
  bool started_ = false;
  double started_at_s_ = 0.0;
  double last_stimulating_s_ = -1.0;
  std::int64_t beyond_limits_ = 0;
  std::int64_t received_ = 0;
};

/// What a faulty crank sensor does to every sample from injection on.
enum class SensorFault : std::uint8_t {
  none = 0,
  dropout,  ///< no sample: valid = false (a cable or a reporting device gone quiet)
  stale,    ///< the last sample again and again (same sequence: a frozen driver)
  spasm,    ///< the measured crank torque jumps by `value` N m (a spasm)
  cadence,  ///< the measured cadence jumps to `value` rpm
};

class FaultInjectingErgometer final : public devices::Ergometer {
 public:
  explicit FaultInjectingErgometer(std::shared_ptr<devices::Ergometer> inner);
  devices::CrankSample read() noexcept override;
  double sample_age_s() const noexcept override { return inner_->sample_age_s(); }
  void set_resistance(double level) noexcept override { inner_->set_resistance(level); }
  void set_mode(devices::ErgometerMode mode) noexcept override { inner_->set_mode(mode); }
  void set_motor_cadence_rpm(double cadence_rpm) noexcept override {
    inner_->set_motor_cadence_rpm(cadence_rpm);
  }
  bool faulted() const noexcept override { return inner_->faulted(); }
  bool set_duty_cycle_percent(double percent) noexcept override {
    return inner_->set_duty_cycle_percent(percent);
  }
  bool set_moment_limits_Nm(double lower, double upper) noexcept override {
    return inner_->set_moment_limits_Nm(lower, upper);
  }
  bool set_static_compensation_Nm(double moment) noexcept override {
    return inner_->set_static_compensation_Nm(moment);
  }

  /// Every later read() carries the fault (`value`: the spasm torque or the cadence).
  void inject(SensorFault fault, double value = 0.0) noexcept {
    fault_ = fault;
    value_ = value;
  }

 private:
  std::shared_ptr<devices::Ergometer> inner_;
  SensorFault fault_ = SensorFault::none;
  double value_ = 0.0;
  devices::CrankSample last_{};
};

}  // namespace fesctl::simulation
