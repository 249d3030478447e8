#pragma once
// Simulated stimulator, crank sensor/trainer and intensity dial over a SimulatedWorld.
// They implement devices/stimulator.hpp and devices/ergometer.hpp exactly as the
// ScienceMode and trainer drivers do, including their failure modes, which tests and
// sessions can inject (link loss, device error, a frozen or NaN crank sensor, a trainer
// fault) to exercise the safety supervisor.
//
// update(), stop(), read(), set_resistance() allocate nothing and throw nothing.
#include <cstdint>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/simulation/simulated_world.hpp"

namespace fesctl::simulation {

/// Limits of the simulated stimulator hardware: the trike's 8-channel stimulator of seed
/// 000 §2.1 (currents up to 120 mA, pulse widths 0..800 us; 127 mA is the 7-bit current
/// field of ScienceMode). The session's safety limits are normally tighter.
struct SimulatedStimulatorLimits {
  double max_current_mA = 127.0;
  double max_pulse_width_us = 800.0;
};

class SimulatedStimulator final : public devices::Stimulator {
 public:
  explicit SimulatedStimulator(SimulatedWorld& world, SimulatedStimulatorLimits limits = {});
  /// Throws std::runtime_error when the configuration has no active channel or a period
  /// the device cannot do (main period outside 8..1024 ms, as ScienceMode).
  void start(const devices::ChannelListConfig& config) override;
  /// A pulse beyond the hardware limits latches limit_violation and stops (a real device
  /// refuses it too); inactive channels are not stimulated.
  void update(std::span<const devices::ChannelPulse> pulses) noexcept override;
  void stop() noexcept override;
  devices::StimulatorStatus status() const noexcept override { return status_; }

  /// Fault injection: latches the fault and stops stimulation, as the device would.
  void inject_fault(devices::StimulatorFault fault) noexcept;
  const devices::ChannelListConfig& config() const noexcept { return config_; }

 private:
  SimulatedWorld& world_;
  SimulatedStimulatorLimits limits_;
  devices::ChannelListConfig config_;
  devices::StimulatorStatus status_;
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> masked_{};
};

class SimulatedErgometer final : public devices::Ergometer {
 public:
  explicit SimulatedErgometer(SimulatedWorld& world) : world_(world) {}
  /// The encoder angle (10-bit) and filtered cadence of the virtual cyclist, the active
  /// crank torque and the trainer's brake power.
  devices::CrankSample read() noexcept override;
  /// Brake torque per rad/s at the crank (N m s/rad), plants::VirtualCyclist.
  void set_resistance(double level) noexcept override;
  /// Only the isotonic trainer is simulated: a motor mode latches a fault.
  void set_mode(devices::ErgometerMode mode) noexcept override;
  void set_motor_cadence_rpm(double) noexcept override {}
  bool faulted() const noexcept override { return faulted_; }

  // Fault injection.
  void freeze_sensor(bool frozen) noexcept { frozen_ = frozen; }
  void inject_nan(bool nan) noexcept { nan_ = nan; }
  void inject_fault() noexcept { faulted_ = true; }

 private:
  SimulatedWorld& world_;
  bool frozen_ = false;
  bool nan_ = false;
  bool faulted_ = false;
  devices::CrankSample last_{};
};

class SimulatedIntensityDial final : public devices::IntensityDial {
 public:
  explicit SimulatedIntensityDial(double intensity = 0.0) { set(intensity); }
  double intensity() const noexcept override { return intensity_; }
  /// Clamped to [0, 1] like the potentiometer's travel; NaN reads as 0.
  void set(double intensity) noexcept;

 private:
  double intensity_ = 0.0;
};

}  // namespace fesctl::simulation
