#include "fesctl/design/design_spec.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesctl::design {

namespace {

[[noreturn]] void bad(const std::string& field, double value, const std::string& why) {
  std::ostringstream os;
  os << "design spec: " << field << " = " << value << " " << why;
  throw std::invalid_argument(os.str());
}

void check_rise_time(const char* field, double t, int order, const char* order_field) {
  if (!std::isfinite(t) || t < 0.0) bad(field, t, "must be a finite rise time >= 0 s");
  if (order != 1 && order != 2) bad(order_field, order, "must be 1 or 2");
}

}  // namespace

void RepetitiveSpec::validate() const {
  if (period_samples < 2) bad("repetitive.period_samples", period_samples, "must be >= 2");
  if (!(gain > 0.0 && gain < 2.0)) bad("repetitive.gain", gain, "must lie in (0, 2) (thesis (2.61))");
  if (!(cancel_max_radius > 0.0 && cancel_max_radius < 1.0))
    bad("repetitive.cancel_max_radius", cancel_max_radius, "must lie in (0, 1)");
  if (!(cancel_min_damping >= 0.0 && cancel_min_damping <= 1.0))
    bad("repetitive.cancel_min_damping", cancel_min_damping, "must lie in [0, 1]");
}

void DesignSpec::validate(double Ts_s) const {
  if (!std::isfinite(Ts_s) || !(Ts_s > 0.0)) bad("Ts_s", Ts_s, "must be > 0");
  for (const auto& f : Rd) f.validate(Ts_s);
  for (const auto& f : Sd) f.validate(Ts_s);
  if (disturbance)
    for (const auto& f : *disturbance) f.validate(Ts_s);
  if (method == Method::lqg && (!std::isfinite(rho) || !(rho > 0.0)))
    bad("rho", rho, "must be > 0 (thesis (2.42))");
  check_rise_time("observer_rise_time_s", observer_rise_time_s, observer_order, "observer_order");
  check_rise_time("reference_rise_time_s", reference_rise_time_s, reference_order, "reference_order");
  check_rise_time("closed_loop_rise_time_s", closed_loop_rise_time_s, closed_loop_order,
                  "closed_loop_order");
  if (method == Method::lqg && separation == Separation::incomplete)
    throw std::invalid_argument(
        "design spec: separation = \"incomplete\" (Ā_cl = A_r A_o) applies to pole placement only; "
        "LQG places D_c C");
  if (cancel == Cancellation::well_damped) {
    if (!(cancel_max_radius > 0.0 && cancel_max_radius < 1.0))
      bad("cancel_max_radius", cancel_max_radius, "must lie in (0, 1)");
    if (!(cancel_min_damping >= 0.0 && cancel_min_damping <= 1.0))
      bad("cancel_min_damping", cancel_min_damping, "must lie in [0, 1]");
  }
  if (std::isnan(u_min)) bad("u_min", u_min, "is NaN");
  if (std::isnan(u_max)) bad("u_max", u_max, "is NaN");
  if (!(u_min < u_max)) {
    std::ostringstream os;
    os << "design spec: u_min = " << u_min << " must be < u_max = " << u_max;
    throw std::invalid_argument(os.str());
  }
  if (!std::isfinite(gain_scale) || !(gain_scale > 0.0)) bad("gain_scale", gain_scale, "must be > 0");
  if (repetitive) repetitive->validate();
}

std::string to_string(Method m) { return m == Method::lqg ? "lqg" : "pole_placement"; }
std::string to_string(Separation s) { return s == Separation::complete ? "complete" : "incomplete"; }
std::string to_string(Cancellation c) {
  switch (c) {
    case Cancellation::none: return "none";
    case Cancellation::poles: return "poles";
    case Cancellation::zeros: return "zeros";
    case Cancellation::well_damped: return "well_damped";
  }
  return "?";
}
std::string to_string(AntiWindup a) { return a == AntiWindup::observer ? "observer" : "deadbeat"; }
std::string to_string(QFilter q) { return q == QFilter::unity ? "unity" : "fir3"; }

}  // namespace fesctl::design
