#pragma once
// Input devices beside the stimulator and the crank: the foot-pitch sensor of the drop-foot
// system (Seel/Schauer/Raisch 2013 §3: an inertial sensor on the foot) and the manual
// intensity dial (devices/ergometer.hpp, IntensityDial; seed 000 §2.1, thesis §5.6).
// Real-time contract as for Stimulator: read() / intensity() allocate and throw nothing.
#include <atomic>
#include <cstdint>

#include "fesctl/devices/ergometer.hpp"

namespace fesctl::devices {

struct PitchSample {
  double t_s = 0.0;            ///< receive time (the driver's clock)
  double pitch_deg = 0.0;      ///< angle of the foot with the horizontal, sagittal plane
  bool valid = false;          ///< false before the first sample and when the stream is stale
  std::uint32_t sequence = 0;  ///< increments with every new sample
};

class PitchSensor {
 public:
  virtual ~PitchSensor() = default;
  virtual PitchSample read() noexcept = 0;
  /// The stream stopped (port gone) or kept sending lines that do not parse.
  virtual bool faulted() const noexcept = 0;
};

/// A dial set by hand: the simulated dial of the tests and of simulated sessions.
class SettableDial final : public IntensityDial {
 public:
  explicit SettableDial(double value = 0.0) noexcept { set(value); }
  /// Any value is stored; the users clamp it (intensity_from_dial in runtime/).
  void set(double value) noexcept { value_.store(value, std::memory_order_relaxed); }
  double intensity() const noexcept override { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<double> value_{0.0};
};

}  // namespace fesctl::devices
