#include "fesctl/model/rise_time_spec.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::model {

namespace {
void check(double rise_time_s, double Ts_s, const char* who) {
  if (!std::isfinite(rise_time_s) || !(rise_time_s > 0.0)) {
    throw std::invalid_argument(std::string(who) + ": rise_time_s = " + std::to_string(rise_time_s) +
                                " must be positive and finite");
  }
  if (!std::isfinite(Ts_s) || !(Ts_s > 0.0)) {
    throw std::invalid_argument(std::string(who) + ": Ts_s = " + std::to_string(Ts_s) + " must be positive and finite");
  }
}
}  // namespace

poly::Polynomial first_order_from_rise_time(double rise_time_s, double Ts_s) {
  check(rise_time_s, Ts_s, "first_order_from_rise_time");
  return poly::Polynomial{1.0, -std::exp(-Ts_s / rise_time_s)};  // (2.55)
}

poly::Polynomial second_order_from_rise_time(double rise_time_s, double Ts_s) {
  check(rise_time_s, Ts_s, "second_order_from_rise_time");
  const double w0 = 3.2 / rise_time_s;
  const double p = std::exp(-w0 * Ts_s);
  return poly::Polynomial{1.0, -2.0 * p, p * p};  // (2.56)
}

}  // namespace fesctl::model
