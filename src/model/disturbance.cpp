#include "fesctl/model/disturbance.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::model {

using poly::Polynomial;

Polynomial constant_disturbance() { return Polynomial{1.0, -1.0}; }
Polynomial ramp_disturbance() { return Polynomial{1.0, -2.0, 1.0}; }
Polynomial parabola_disturbance() { return Polynomial{1.0, -3.0, 3.0, -1.0}; }

Polynomial sinusoid_disturbance(double omega_rad_s, double Ts_s) {
  if (!std::isfinite(omega_rad_s) || omega_rad_s < 0.0) {
    throw std::invalid_argument("sinusoid_disturbance: omega_rad_s = " + std::to_string(omega_rad_s) +
                                " must be finite and >= 0");
  }
  if (!std::isfinite(Ts_s) || !(Ts_s > 0.0)) {
    throw std::invalid_argument("sinusoid_disturbance: Ts_s = " + std::to_string(Ts_s) + " must be positive");
  }
  return Polynomial{1.0, -2.0 * std::cos(omega_rad_s * Ts_s), 1.0};
}

Polynomial periodic_disturbance(int N) {
  if (N < 1) throw std::invalid_argument("periodic_disturbance: period N = " + std::to_string(N) + " must be >= 1");
  std::vector<double> c(static_cast<std::size_t>(N) + 1, 0.0);
  c.front() = 1.0;
  c.back() = -1.0;
  return Polynomial(std::move(c));
}

}  // namespace fesctl::model
