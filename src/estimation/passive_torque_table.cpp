#include "fesctl/estimation/passive_torque_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fesctl/estimation/crank_ekf.hpp"

namespace fesctl::estimation {

PassiveTorqueTable PassiveTorqueTable::from_passive_trial(std::span<const double> angle_deg,
                                                          std::span<const double> motor_moment_Nm, int bins) {
  if (bins < 4) throw std::invalid_argument("passive torque table: bins = " + std::to_string(bins) + " must be >= 4");
  if (angle_deg.size() != motor_moment_Nm.size())
    throw std::invalid_argument("passive torque table: " + std::to_string(angle_deg.size()) + " angles but " +
                                std::to_string(motor_moment_Nm.size()) + " moments");
  std::vector<double> sum(static_cast<std::size_t>(bins), 0.0);
  std::vector<int> count(static_cast<std::size_t>(bins), 0);
  for (std::size_t i = 0; i < angle_deg.size(); ++i) {
    if (!std::isfinite(angle_deg[i]) || !std::isfinite(motor_moment_Nm[i]))
      throw std::invalid_argument("passive torque table: sample " + std::to_string(i) + " is not finite");
    const int k = std::min(bins - 1, static_cast<int>(wrap_degrees(angle_deg[i]) / 360.0 * bins));
    sum[static_cast<std::size_t>(k)] -= motor_moment_Nm[i];  // m_P = -m_M (5.28)
    ++count[static_cast<std::size_t>(k)];
  }
  for (int k = 0; k < bins; ++k) {
    if (count[static_cast<std::size_t>(k)] == 0)
      throw std::invalid_argument("passive torque table: bin " + std::to_string(k) + " (" +
                                  std::to_string(360.0 * k / bins) + " deg) has no sample");
    sum[static_cast<std::size_t>(k)] /= count[static_cast<std::size_t>(k)];
  }
  return PassiveTorqueTable(std::move(sum));
}

PassiveTorqueTable::PassiveTorqueTable(std::vector<double> passive_torque_Nm) : values_(std::move(passive_torque_Nm)) {
  if (values_.size() < 4)
    throw std::invalid_argument("passive torque table: " + std::to_string(values_.size()) + " bins, need >= 4");
  for (std::size_t k = 0; k < values_.size(); ++k)
    if (!std::isfinite(values_[k]))
      throw std::invalid_argument("passive torque table: bin " + std::to_string(k) + " is not finite");
}

double PassiveTorqueTable::lookup(double angle_deg) const noexcept {
  const int n = bins();
  // Position in bins relative to the centre of bin 0.
  const double x = wrap_degrees(angle_deg) / 360.0 * n - 0.5;
  const double fl = std::floor(x);
  const double frac = x - fl;
  const int k0 = (static_cast<int>(fl) % n + n) % n;
  const int k1 = (k0 + 1) % n;
  return (1.0 - frac) * values_[static_cast<std::size_t>(k0)] + frac * values_[static_cast<std::size_t>(k1)];
}

}  // namespace fesctl::estimation
