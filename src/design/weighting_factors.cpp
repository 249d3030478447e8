#include "fesctl/design/weighting_factors.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace fesctl::design {

WeightingFactor WeightingFactor::integrator() {
  WeightingFactor f;
  f.kind = Kind::integrator;
  return f;
}
WeightingFactor WeightingFactor::nyquist() {
  WeightingFactor f;
  f.kind = Kind::nyquist;
  return f;
}
WeightingFactor WeightingFactor::sinusoid(double omega_rad_s) {
  WeightingFactor f;
  f.kind = Kind::sinusoid;
  f.omega_rad_s = omega_rad_s;
  return f;
}
WeightingFactor WeightingFactor::period(int period_samples) {
  WeightingFactor f;
  f.kind = Kind::period;
  f.period_samples = period_samples;
  return f;
}
WeightingFactor WeightingFactor::given(std::vector<double> coefficients_lowest_first) {
  WeightingFactor f;
  f.kind = Kind::coefficients;
  f.coefficients = std::move(coefficients_lowest_first);
  return f;
}

void WeightingFactor::validate(double Ts_s) const {
  switch (kind) {
    case Kind::integrator:
    case Kind::nyquist:
      return;
    case Kind::sinusoid: {
      const double nyquist_rad_s = std::numbers::pi / Ts_s;
      if (!std::isfinite(omega_rad_s) || !(omega_rad_s > 0.0) || !(omega_rad_s < nyquist_rad_s)) {
        std::ostringstream os;
        os << "sinusoid factor: sinusoid_rad_s = " << omega_rad_s << " must lie in (0, "
           << nyquist_rad_s << ") rad/s (below the Nyquist frequency for Ts = " << Ts_s << " s)";
        throw std::invalid_argument(os.str());
      }
      return;
    }
    case Kind::period:
      if (period_samples < 1) {
        throw std::invalid_argument("period factor: period_samples = " +
                                    std::to_string(period_samples) + " must be >= 1");
      }
      return;
    case Kind::coefficients:
      if (coefficients.empty()) throw std::invalid_argument("weighting factor: empty coefficient list");
      for (std::size_t i = 0; i < coefficients.size(); ++i) {
        if (!std::isfinite(coefficients[i])) {
          throw std::invalid_argument("weighting factor: coefficient " + std::to_string(i) + " = " +
                                      std::to_string(coefficients[i]) + " is not finite");
        }
      }
      if (coefficients[0] == 0.0) {
        throw std::invalid_argument("weighting factor: leading coefficient c_0 = 0 (a delay is not a weighting factor)");
      }
      return;
  }
}

poly::Polynomial WeightingFactor::polynomial(double Ts_s) const {
  validate(Ts_s);
  switch (kind) {
    case Kind::integrator:
      return poly::Polynomial{1.0, -1.0};
    case Kind::nyquist:
      return poly::Polynomial{1.0, 1.0};
    case Kind::sinusoid:
      return poly::Polynomial{1.0, -2.0 * std::cos(omega_rad_s * Ts_s), 1.0};  // (2.28)
    case Kind::period: {
      std::vector<double> c(static_cast<std::size_t>(period_samples) + 1, 0.0);
      c.front() = 1.0;
      c.back() = -1.0;  // (2.57)
      return poly::Polynomial(std::move(c));
    }
    case Kind::coefficients:
      break;
  }
  return poly::Polynomial(coefficients);
}

std::string WeightingFactor::describe() const {
  std::ostringstream os;
  switch (kind) {
    case Kind::integrator:
      return "integrator";
    case Kind::nyquist:
      return "nyquist";
    case Kind::sinusoid:
      os << "sinusoid(" << omega_rad_s << " rad/s)";
      return os.str();
    case Kind::period:
      os << "period(" << period_samples << ")";
      return os.str();
    case Kind::coefficients:
      os << poly::Polynomial(coefficients).to_string();
      return os.str();
  }
  return "?";
}

poly::Polynomial product(const std::vector<WeightingFactor>& factors, double Ts_s) {
  poly::Polynomial p{1.0};
  for (const WeightingFactor& f : factors) p *= f.polynomial(Ts_s);
  return p;
}

}  // namespace fesctl::design
