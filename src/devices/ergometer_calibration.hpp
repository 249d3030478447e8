#pragma once
// Calibration of a THERA-vital-like motorised ergometer's signals and set-points (thesis
// §5.4.1). The factory conversions of Tables 5.1-5.2 are not exact; the calibration
// constants below map the device's integer values to physical units and back.
//
// Note: (5.8) prints k_ma (m_M^T* + k_mb); the calibration itself (5.6) and its inverse
// (5.10)-(5.11) are k_ma m_M^T* + k_mb, which is what is implemented (and what the
// least-squares fit of (5.8) estimates).
#include <algorithm>
#include <cmath>

namespace fesctl::devices {

struct ErgometerCalibration {
  double k_ma_Nm = 0.3389;     ///< (5.6) thesis Table 5.4, customised controller
  double k_mb_Nm = -0.135;
  double k_lower_a_Nm = -0.12; ///< (5.13)
  double k_lower_b_Nm = -1.37;
  double k_upper_a_Nm = 0.15;  ///< (5.12), = factory calibration
  double cadence_rpm_per_count = 0.5;           ///< Table 5.1, omega_T* = 0.5 cadence
  double cadence_reference_rpm_per_count = 0.75;  ///< Table 5.2

  /// m_M^C* = k_ma moment + k_mb (5.6), N m.
  double motor_moment_Nm(int moment_count) const noexcept { return k_ma_Nm * moment_count + k_mb_Nm; }
  /// omega_T* in rpm from the device's cadence count (factory, Table 5.1).
  double sensed_cadence_rpm(int cadence_count) const noexcept { return cadence_rpm_per_count * cadence_count; }
  /// scm = floor((M^_s - k_mb) / k_ma) (5.11), clamped to 0..150.
  int static_compensation_setting(double moment_Nm) const noexcept {
    return clamp_setting(std::floor((moment_Nm - k_mb_Nm) / k_ma_Nm), 0, 150);
  }
  /// lb_m = floor((m_lower - k_lower_b) / k_lower_a) (5.14), clamped to 0..150.
  int lower_limit_setting(double lower_Nm) const noexcept {
    return clamp_setting(std::floor((lower_Nm - k_lower_b_Nm) / k_lower_a_Nm), 0, 150);
  }
  /// ub_m = floor(m_upper / k_upper_a) (5.15), clamped to 0..150.
  int upper_limit_setting(double upper_Nm) const noexcept {
    return clamp_setting(std::floor(upper_Nm / k_upper_a_Nm), 0, 150);
  }
  /// cad_r = floor(omega_r / k_omega / 0.75) (5.16)-(5.17), clamped to -80..80.
  int cadence_reference_setting(double cadence_rpm, double k_omega) const noexcept {
    return clamp_setting(std::floor(cadence_rpm / k_omega / cadence_reference_rpm_per_count), -80, 80);
  }

 private:
  static int clamp_setting(double v, int lo, int hi) noexcept {
    if (!std::isfinite(v)) return 0;
    return static_cast<int>(std::clamp(v, static_cast<double>(lo), static_cast<double>(hi)));
  }
};

}  // namespace fesctl::devices
