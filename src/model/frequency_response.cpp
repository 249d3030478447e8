#include "fesctl/model/frequency_response.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fesctl::model {

namespace {

// Continuous phase (rad) of the factor 1 - r e^{-jx} for x in [0, pi]: principal arg for
// |r| < 1 (the factor stays in Re > 0); for |r| > 1, 1 - r e^{-jx} = e^{-jx} (-r)(1 - e^{jx}/r)
// with 1 - e^{jx}/r in Re > 0. Roots on the circle keep the principal value (a true jump).
double factor_phase(Complex r, double x) {
  const Complex e = std::polar(1.0, x);
  if (std::abs(r) <= 1.0) return std::arg(1.0 - r / e);
  return -x + std::arg(-r) + std::arg(1.0 - e / r);
}

}  // namespace

std::vector<FrequencyPoint> frequency_response(const TransferFunction& G, const std::vector<double>& omegas) {
  const double nyquist = std::numbers::pi / G.Ts_s();
  // G = q^-(nk+kb) b_kb prod(1 - z_i q^-1) / prod(1 - p_i q^-1): the phase is the sum of
  // continuous factor phases, so it does not depend on how dense the grid is.
  const std::vector<Complex> zeros = G.zeros();
  const std::vector<Complex> poles = G.poles();
  const int kb = G.B().delay_order();
  const double lead = G.B()[kb];
  auto phase_rad = [&](double x) {
    double phase = (lead < 0.0 ? std::numbers::pi : 0.0) - (G.nk() + kb) * x;
    for (const Complex& z : zeros) phase += factor_phase(z, x);
    for (const Complex& q : poles) phase -= factor_phase(q, x);
    return phase;
  };
  // Whole turns chosen so that the phase at omega = 0 lies in (-180, 180] deg.
  const double turns = std::round(phase_rad(0.0) / (2.0 * std::numbers::pi));
  std::vector<FrequencyPoint> out;
  out.reserve(omegas.size());
  for (std::size_t i = 0; i < omegas.size(); ++i) {
    const double w = omegas[i];
    if (!std::isfinite(w) || w < 0.0 || w > nyquist * (1.0 + 1e-12)) {
      throw std::invalid_argument("frequency_response: omega[" + std::to_string(i) + "] = " + std::to_string(w) +
                                  " rad/s must lie in [0, pi/Ts = " + std::to_string(nyquist) + "]");
    }
    if (i > 0 && !(w > omegas[i - 1])) {
      throw std::invalid_argument("frequency_response: omega[" + std::to_string(i) + "] = " + std::to_string(w) +
                                  " rad/s is not above the previous frequency");
    }
    const double x = w * G.Ts_s();
    FrequencyPoint p;
    p.omega_rad_s = w;
    p.response = G.frequency_response(w);
    p.magnitude = std::abs(p.response);
    p.magnitude_db = 20.0 * std::log10(p.magnitude);
    p.phase_deg = (phase_rad(x) - 2.0 * std::numbers::pi * turns) * 180.0 / std::numbers::pi;
    out.push_back(p);
  }
  return out;
}

std::vector<double> log_frequency_grid(double omega_min, double omega_max, int n) {
  if (!(omega_min > 0.0) || !(omega_max > omega_min) || !std::isfinite(omega_max)) {
    throw std::invalid_argument("log_frequency_grid: need 0 < omega_min < omega_max, got " + std::to_string(omega_min) +
                                ", " + std::to_string(omega_max));
  }
  if (n < 2) throw std::invalid_argument("log_frequency_grid: n = " + std::to_string(n) + " must be >= 2");
  std::vector<double> w(static_cast<std::size_t>(n));
  const double a = std::log10(omega_min), b = std::log10(omega_max);
  for (int i = 0; i < n; ++i) w[static_cast<std::size_t>(i)] = std::pow(10.0, a + (b - a) * i / (n - 1));
  w.back() = omega_max;
  return w;
}

}  // namespace fesctl::model
