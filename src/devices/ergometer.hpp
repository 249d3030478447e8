#pragma once
// Crank/ergometer interfaces: a crank angle sensor, a trainer whose resistance can be set
// (isotonic trainer, seed 000 §2), and a motorised ergometer (MOTOmed, thesis §5.3).
// Real-time contract as for Stimulator: read()/set_*() allocate and throw nothing.
#include <cstdint>

namespace fesctl::devices {

struct CrankSample {
  double t_s = 0.0;             ///< time stamp of the measurement
  /// Crank angle in [0, 2 pi), in the convention of the stimulation pattern it feeds: the
  /// simulated trike uses the thesis Fig. 4.12 zero (arms horizontal, right crank towards
  /// the hip, stim/crank_angle.hpp); the MOTOmed driver reports the right crank at top
  /// (the device's left crank at 12 o'clock + 180 deg). A pattern file must match its device.
  double angle_rad = 0.0;
  double cadence_rpm = 0.0;     ///< crank speed
  double torque_Nm = 0.0;       ///< measured crank torque (0 if the device has none)
  double power_W = 0.0;         ///< measured mechanical power (0 if none)
  bool valid = false;           ///< false when no fresh sample is available
  std::uint32_t sequence = 0;   ///< increments with every new sample (staleness check)
};

class CrankSensor {
 public:
  virtual ~CrankSensor() = default;
  virtual CrankSample read() noexcept = 0;
  /// Mean age of the sample read() returns (report interval / 2 + transfer): the link's
  /// share of the angle's delay, added to the pattern latency like the stimulator's.
  virtual double sample_age_s() const noexcept { return 0.0; }
};

enum class ErgometerMode : std::uint8_t {
  isotonic = 0,    ///< resistance set, cadence free
  isokinetic = 1,  ///< motor holds the cadence (speed-controlled)
  passive = 2,     ///< motor drives the legs, no stimulation work needed
  duty_cycle = 3,  ///< motor controller off, PWM duty cycle set directly (thesis §5.3)
};

class Ergometer : public CrankSensor {
 public:
  /// Trainer resistance level (device units; the simulated trainer uses N m of braking
  /// torque per rad/s, see plants/).
  virtual void set_resistance(double level) noexcept = 0;
  virtual void set_mode(ErgometerMode mode) noexcept = 0;
  /// Motor speed set-point for isokinetic/passive modes.
  virtual void set_motor_cadence_rpm(double cadence_rpm) noexcept = 0;
  virtual bool faulted() const noexcept = 0;

  // Motorised ergometer set-points of thesis Table 5.2 / Fig. 5.4, in physical units (the
  // device converts with its calibration, devices/ergometer_calibration.hpp). A device
  // without the feature ignores the call and returns false.
  /// PWM duty cycle in percent (-100..100), used in ErgometerMode::duty_cycle.
  virtual bool set_duty_cycle_percent(double) noexcept { return false; }
  /// Limits [m_lower, m_upper] of the speed controller's moment (N m).
  virtual bool set_moment_limits_Nm(double /*lower*/, double /*upper*/) noexcept { return false; }
  /// Static-friction compensation moment M^_s (N m).
  virtual bool set_static_compensation_Nm(double) noexcept { return false; }
};

/// The clinician's manual intensity dial (thesis §5.5), 0..1.
class IntensityDial {
 public:
  virtual ~IntensityDial() = default;
  virtual double intensity() const noexcept = 0;
};

}  // namespace fesctl::devices
