#pragma once
// devices::Ergometer over the virtual motorised ergometer (plants/motorised_ergometer.hpp):
// set-points in physical units are converted to the device's integer settings with the
// host's calibration (5.11), (5.14)-(5.17) exactly as a driver for the real trainer would;
// read() reports what the device sends (the 0.5-rpm cadence count, the calibrated moment
// (5.6) and, in configuration 2, the 8-bit absolute angle). Angle estimation (EKF, sector
// disk) is the caller's: the sample carries the absolute angle when configured, else it
// is marked invalid for the angle (angle_rad = NaN).
//
// read() and the set_* calls allocate and throw nothing.
#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/ergometer_calibration.hpp"
#include "fesctl/plants/motorised_ergometer.hpp"

namespace fesctl::simulation {

class SimulatedMotorisedErgometer final : public devices::Ergometer {
 public:
  SimulatedMotorisedErgometer(plants::MotorisedErgometer& device, devices::ErgometerCalibration calibration,
                              bool absolute_angle_sensor)
      : device_(device), calibration_(calibration), absolute_(absolute_angle_sensor) {}

  devices::CrankSample read() noexcept override;
  /// No brake on this device: the resistance is the lower moment limit (N m, >= 0).
  void set_resistance(double level) noexcept override;
  void set_mode(devices::ErgometerMode mode) noexcept override;
  /// omega_r: sent as cad_r with the current k_omega (5.17).
  void set_motor_cadence_rpm(double cadence_rpm) noexcept override;
  bool faulted() const noexcept override { return false; }
  bool set_duty_cycle_percent(double percent) noexcept override;
  bool set_moment_limits_Nm(double lower, double upper) noexcept override;
  bool set_static_compensation_Nm(double moment) noexcept override;

  /// The EKF's k_omega, used by set_motor_cadence_rpm (5.16).
  void set_k_omega(double k_omega) noexcept;

 private:
  plants::MotorisedErgometer& device_;
  devices::ErgometerCalibration calibration_;
  bool absolute_;
  double k_omega_ = 1.0;
  double upper_Nm_ = 0.0;
};

}  // namespace fesctl::simulation
