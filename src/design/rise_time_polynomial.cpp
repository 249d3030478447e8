#include "fesctl/design/rise_time_polynomial.hpp"

#include "fesctl/model/rise_time_spec.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::design {

poly::Polynomial rise_time_polynomial(double rise_time_s, double Ts_s, int order) {
  if (!std::isfinite(rise_time_s) || rise_time_s < 0.0) {
    throw std::invalid_argument("rise time t_r = " + std::to_string(rise_time_s) +
                                " s must be finite and >= 0");
  }
  if (!std::isfinite(Ts_s) || !(Ts_s > 0.0)) {
    throw std::invalid_argument("sample time Ts_s = " + std::to_string(Ts_s) + " must be > 0");
  }
  if (order != 1 && order != 2) {
    throw std::invalid_argument("rise-time polynomial order = " + std::to_string(order) +
                                " must be 1 or 2");
  }
  if (rise_time_s == 0.0) return poly::Polynomial{1.0};
  if (order == 1) return model::first_order_from_rise_time(rise_time_s, Ts_s);  // (2.55)
  return model::second_order_from_rise_time(rise_time_s, Ts_s);                 // (2.56)
}

}  // namespace fesctl::design
