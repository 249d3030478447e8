#pragma once
// Extended Kalman filter for the crank state of a motorised ergometer (thesis §5.4.3,
// (5.18)-(5.26)). Numerical only: it fuses a cadence measurement that carries an unknown,
// slowly varying scale (k_omega), a motor-moment measurement and discrete angle
// measurements arriving at their own rates.
//
// State (thesis (5.19)), in the units the thesis tunes the filter in:
//   x = [ omega_T  (rpm, the device's sensed cadence)
//         phi      (deg, crank angle, kept in [0, 360))
//         k_omega  (-, calibration factor: true cadence = k_omega omega_T, (5.5))
//         m_M      (N m, motor moment) ]
// Random-walk model (5.18), (5.22) with step t_k:
//   x1' = x1 + w_omega,  x2' = x2 + 6 t_k x3 x1  (6 deg/s per rpm),  x3' = x3 + w_k,
//   x4' = x4 + w_m
// Measurements (5.21): y = [omega_T*, phi*, m_M^C*] with H = diag-selection by the
// availability flags delta1 (a new serial sample: cadence and moment) and delta2 (a new
// angle: sector border or absolute sensor). The angle innovation is wrapped to
// (-180, 180] deg so the state can wrap.
//
// step() implements (5.23)-(5.26) with fixed-size matrices: it allocates and throws
// nothing. Parameters are checked once at construction (std::invalid_argument naming the
// field).
#include <Eigen/Dense>

namespace fesctl::estimation {

using CrankState = Eigen::Matrix<double, 4, 1>;
using CrankCovariance = Eigen::Matrix<double, 4, 4>;
using CrankMeasurementCovariance = Eigen::Matrix<double, 3, 3>;

struct CrankEkfParameters {
  double step_s = 0.005;             ///< t_k, the filter's constant sample time
  CrankMeasurementCovariance Rv;     ///< [rpm^2, deg^2, N m^2] covariance of v
  CrankCovariance Rw;                ///< covariance of w, state order (5.19)
  CrankCovariance P0;                ///< P~(0), state order (5.19)
  CrankState x0;                     ///< x~(0), state order (5.19)

  /// Thesis §5.4.3 "settings for measurement configuration 1" (sector disk) and
  /// "configuration 2" (8-bit absolute angle sensor). The printed R_w, P~(0) and x~(0)
  /// are ordered [omega, k_omega, phi, m] (x~(0) = [0 1 0 0] puts k_omega = 1 second,
  /// R_w's zero sits where the angle has no noise (5.22)); they are permuted here into the
  /// order (5.19) [omega, phi, k_omega, m].
  static CrankEkfParameters configuration1();
  static CrankEkfParameters configuration2();
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Which measurements arrived at this step (thesis (5.21)).
struct CrankMeasurement {
  bool has_serial = false;       ///< delta1: cadence and moment sample
  double cadence_T_rpm = 0.0;    ///< omega_T*, uncalibrated sensed cadence
  double motor_moment_Nm = 0.0;  ///< m_M^C*, calibrated motor moment (5.6)
  bool has_angle = false;        ///< delta2
  double angle_deg = 0.0;        ///< phi*
};

class CrankEkf {
 public:
  explicit CrankEkf(const CrankEkfParameters& parameters);

  /// One filter step: correction with the measurements present (5.23)-(5.24), then
  /// propagation (5.25)-(5.26). Afterwards estimate() is the corrected (posterior) state of
  /// this step and the prediction for the next is held internally.
  void step(const CrankMeasurement& y) noexcept;
  void reset() noexcept;

  /// Posterior x^(l) of the last step (before any step: the prior x~(0)).
  const CrankState& estimate() const noexcept { return posterior_; }
  const CrankCovariance& covariance() const noexcept { return posterior_P_; }
  double cadence_T_rpm() const noexcept { return posterior_(0); }
  double angle_deg() const noexcept { return posterior_(1); }
  double angle_rad() const noexcept;
  double k_omega() const noexcept { return posterior_(2); }
  double motor_moment_Nm() const noexcept { return posterior_(3); }
  /// omega^ = k^_omega omega^_T, the calibrated cadence estimate (thesis Fig. 5.14).
  double cadence_rpm() const noexcept { return posterior_(2) * posterior_(0); }
  const CrankEkfParameters& parameters() const noexcept { return p_; }

 private:
  CrankEkfParameters p_;
  CrankState prior_;
  CrankCovariance prior_P_;
  CrankState posterior_;
  CrankCovariance posterior_P_;
};

/// Angle wrapped into [0, 360) deg.
double wrap_degrees(double angle_deg) noexcept;
/// Angle difference wrapped into (-180, 180] deg.
double wrap_degrees_signed(double angle_deg) noexcept;

}  // namespace fesctl::estimation
