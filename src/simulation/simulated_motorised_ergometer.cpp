#include "fesctl/simulation/simulated_motorised_ergometer.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace fesctl::simulation {

devices::CrankSample SimulatedMotorisedErgometer::read() noexcept {
  const plants::ErgometerSerialSample& s = device_.last_serial_sample();
  devices::CrankSample out;
  out.t_s = s.t_s;
  out.cadence_rpm = calibration_.sensed_cadence_rpm(s.cadence_raw);
  out.torque_Nm = calibration_.motor_moment_Nm(s.moment_raw);
  out.angle_rad = absolute_ ? device_.absolute_angle_deg() * std::numbers::pi / 180.0
                            : std::numeric_limits<double>::quiet_NaN();
  out.power_W = out.torque_Nm * out.cadence_rpm * (2.0 * std::numbers::pi / 60.0);
  out.valid = s.sequence > 0;
  out.sequence = s.sequence;
  return out;
}

void SimulatedMotorisedErgometer::set_resistance(double level) noexcept {
  if (std::isfinite(level) && level >= 0.0) set_moment_limits_Nm(-level, upper_Nm_);
}

void SimulatedMotorisedErgometer::set_mode(devices::ErgometerMode mode) noexcept {
  device_.set_mode(mode == devices::ErgometerMode::duty_cycle ? plants::DriveMode::duty_cycle
                                                              : plants::DriveMode::built_in);
}

void SimulatedMotorisedErgometer::set_motor_cadence_rpm(double cadence_rpm) noexcept {
  if (std::isfinite(cadence_rpm)) device_.set_cadence_reference(calibration_.cadence_reference_setting(cadence_rpm, k_omega_));
}

bool SimulatedMotorisedErgometer::set_duty_cycle_percent(double percent) noexcept {
  if (!std::isfinite(percent)) return false;
  device_.set_duty_cycle(static_cast<int>(std::lround(percent)));
  return true;
}

bool SimulatedMotorisedErgometer::set_moment_limits_Nm(double lower, double upper) noexcept {
  if (!std::isfinite(lower) || !std::isfinite(upper)) return false;
  device_.set_lower_limit(calibration_.lower_limit_setting(lower));
  device_.set_upper_limit(calibration_.upper_limit_setting(upper));
  upper_Nm_ = upper;
  return true;
}

bool SimulatedMotorisedErgometer::set_static_compensation_Nm(double moment) noexcept {
  if (!std::isfinite(moment)) return false;
  device_.set_static_compensation(calibration_.static_compensation_setting(moment));
  return true;
}

void SimulatedMotorisedErgometer::set_k_omega(double k_omega) noexcept {
  if (std::isfinite(k_omega) && k_omega > 0.1) k_omega_ = k_omega;
}

}  // namespace fesctl::simulation
