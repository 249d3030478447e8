#pragma once
// Passive crank torque as a function of crank angle, and the active-torque estimate of
// the thesis §5.4.4. Under isokinetic cycling the moment balance is (5.27)
//   m_A + m_P + m_M = 0;
// in a passive trial (Test P, motor only, m_A = 0) the passive moment is the negated motor
// moment, tabulated over the crank angle (5.28)
//   m_P(phi) = -m_M(phi) = LUT(phi),
// and during active cycling (5.29)
//   m^_A = -m^_M - LUT(phi^).
//
// The table has `bins` equal bins over [0, 360) deg; each holds the mean of -m_M over the
// samples that fell into it; lookup interpolates linearly between bin centres, periodically.
// Building may allocate and throws on bad input; lookup() and active_torque_Nm() allocate
// and throw nothing.
#include <span>
#include <vector>

namespace fesctl::estimation {

class PassiveTorqueTable {
 public:
  /// From Test P samples (crank angle in deg, motor moment in N m). Throws
  /// std::invalid_argument when bins < 4, the spans differ in length, a value is not
  /// finite, or a bin received no sample (the trial did not cover the turn).
  static PassiveTorqueTable from_passive_trial(std::span<const double> angle_deg,
                                               std::span<const double> motor_moment_Nm, int bins);
  /// From bin values directly (bin k centred at (k + 1/2) 360 / bins deg).
  explicit PassiveTorqueTable(std::vector<double> passive_torque_Nm);

  /// LUT(phi) (5.28), N m.
  double lookup(double angle_deg) const noexcept;
  /// m^_A = -m^_M - LUT(phi^) (5.29), N m.
  double active_torque_Nm(double motor_moment_Nm, double angle_deg) const noexcept {
    return -motor_moment_Nm - lookup(angle_deg);
  }
  int bins() const noexcept { return static_cast<int>(values_.size()); }
  const std::vector<double>& values() const noexcept { return values_; }

 private:
  std::vector<double> values_;
};

}  // namespace fesctl::estimation
