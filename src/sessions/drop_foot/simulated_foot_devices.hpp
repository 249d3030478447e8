#pragma once
// The devices of the drop-foot session in simulation (Seel/Schauer/Raisch 2013 §3-§5): a
// one-channel stimulator on the tibialis anterior and the inertial foot-pitch sensor,
// both acting on the virtual foot of plants/, and the clock the runtime loop sleeps on,
// which advances the foot by whole stimulation periods under the pulse sent last. The
// loop drives these exactly as it would drive a real stimulator and pitch sensor.
//
// Units at the device boundary: the loop speaks pulse widths in us; the foot model takes
// the normalised pulse width u in [0, 1] (§3), u = pulse_width_us / full_scale_us. The
// full scale is a power of two so that u -> us -> u is exact in binary floating point and
// the session's numbers do not depend on the round trip.
//
// The pitch sensor reports through the loop's sensor sample: the normalised pitch in
// angle_rad (the loop passes it to the command untouched), cadence 0 (the supervisor's
// cadence range is never armed), a new sequence number every period (stale check).
#include <optional>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/input_devices.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/plants/foot_model.hpp"
#include "fesctl/runtime/clock.hpp"

namespace fesctl::sessions {

/// Normalised pulse width 1 in us (a power of two: see above).
inline constexpr double kFootFullScalePulseWidthUs = 256.0;

/// The virtual foot and the pulse it is stimulated with, stepped once per period.
class SimulatedFootWorld {
 public:
  explicit SimulatedFootWorld(const plants::FootParameters& parameters);

  /// Starts a stride (draws its gain and offset) and keeps a copy of the foot at that
  /// point, from which the uncut swing of the stride can be replayed.
  void begin_stride();
  /// The foot as it was at the last begin_stride().
  const plants::VirtualFoot& stride_start() const { return *stride_start_; }

  /// Steps the foot by whole periods Ts until time_s() reaches t_s (nearest period).
  void advance_to(double t_s) noexcept;
  double time_s() const noexcept { return static_cast<double>(steps_) * Ts_s_; }
  /// The pulse width (us) applied from now on; 0 stops stimulation.
  void set_pulse_width_us(double pulse_width_us) noexcept { pulse_width_us_ = pulse_width_us; }
  double last_measurement() const noexcept { return measured_; }
  long steps() const noexcept { return steps_; }
  plants::VirtualFoot& foot() { return foot_; }

 private:
  plants::VirtualFoot foot_;
  std::optional<plants::VirtualFoot> stride_start_;
  double Ts_s_;
  long steps_ = 0;
  double pulse_width_us_ = 0.0;
  double measured_ = 0.0;
};

/// Channel 0 is the tibialis anterior; other channels are ignored.
class SimulatedFootStimulator final : public devices::Stimulator {
 public:
  explicit SimulatedFootStimulator(SimulatedFootWorld& world) : world_(world) {}
  void start(const devices::ChannelListConfig& config) override;
  void update(std::span<const devices::ChannelPulse> pulses) noexcept override;
  void stop() noexcept override;
  devices::StimulatorStatus status() const noexcept override { return status_; }

 private:
  SimulatedFootWorld& world_;
  devices::StimulatorStatus status_;
};

/// The foot-pitch sensor (see above); the trainer calls of the interface do nothing.
class SimulatedFootPitchSensor final : public devices::Ergometer {
 public:
  explicit SimulatedFootPitchSensor(const SimulatedFootWorld& world) : world_(world) {}
  devices::CrankSample read() noexcept override;
  void set_resistance(double) noexcept override {}
  void set_mode(devices::ErgometerMode) noexcept override {}
  void set_motor_cadence_rpm(double) noexcept override {}
  bool faulted() const noexcept override { return false; }

 private:
  const SimulatedFootWorld& world_;
};

/// The virtual foot behind real-device units, for the tests of the hardware path
/// (foot_calibration.hpp): a stimulator that takes the calibrated pulse width in us
/// (u = (pw - pw_min) / (pw_max - pw_min), no pulse = 0) ...
class SimulatedCalibratedFootStimulator final : public devices::Stimulator {
 public:
  SimulatedCalibratedFootStimulator(SimulatedFootWorld& world, double pulse_width_min_us,
                                    double pulse_width_max_us)
      : world_(world), min_us_(pulse_width_min_us), span_us_(pulse_width_max_us - pulse_width_min_us) {}
  void start(const devices::ChannelListConfig& config) override;
  void update(std::span<const devices::ChannelPulse> pulses) noexcept override;
  void stop() noexcept override;
  devices::StimulatorStatus status() const noexcept override { return status_; }
  double last_pulse_width_us() const noexcept { return last_us_; }
  double last_current_mA() const noexcept { return last_mA_; }

 private:
  SimulatedFootWorld& world_;
  double min_us_, span_us_;
  double last_us_ = 0.0, last_mA_ = 0.0;
  devices::StimulatorStatus status_;
};

/// ... and the simulated IMU: the foot's normalised angle as a pitch in degrees,
/// pitch = pitch_min + y (pitch_max - pitch_min), a new sample every period.
class SimulatedFootImu final : public devices::PitchSensor {
 public:
  SimulatedFootImu(const SimulatedFootWorld& world, double pitch_min_deg, double pitch_max_deg)
      : world_(world), min_deg_(pitch_min_deg), span_deg_(pitch_max_deg - pitch_min_deg) {}
  devices::PitchSample read() noexcept override;
  bool faulted() const noexcept override { return false; }

 private:
  const SimulatedFootWorld& world_;
  double min_deg_, span_deg_;
};

/// The loop's clock in simulation: sleeping until t steps the foot to t.
class FootWorldClock final : public runtime::Clock {
 public:
  explicit FootWorldClock(SimulatedFootWorld& world) : world_(world) {}
  double now_s() const noexcept override { return world_.time_s(); }
  void sleep_until(double t_s) noexcept override { world_.advance_to(t_s); }
  bool simulated() const noexcept override { return true; }

 private:
  SimulatedFootWorld& world_;
};

}  // namespace fesctl::sessions
