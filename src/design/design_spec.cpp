#include "fesctl/design/design_spec.hpp"

#include <cmath>

#include "fesctl/config/check_options.hpp"
#include "fesctl/base/checks.hpp"

namespace fesctl::design {

void RepetitiveSpec::validate() const { config::check_options(*this, "design spec: repetitive."); }

void DesignSpec::validate(double Ts_s) const {
  if (!std::isfinite(Ts_s) || !(Ts_s > 0.0)) input_error("design spec: Ts_s", Ts_s, "must be > 0");
  config::check_options(*this, "design spec: ");
  for (const auto& f : Rd) f.validate(Ts_s);
  for (const auto& f : Sd) f.validate(Ts_s);
  if (disturbance)
    for (const auto& f : *disturbance) f.validate(Ts_s);
  if (method == Method::lqg && separation == Separation::incomplete)
    throw InputError(
        "design spec: separation = \"incomplete\" (Ā_cl = A_r A_o) applies to pole placement only; "
        "LQG places D_c C");
  if (!(u_min < u_max)) input_error("design spec: u_min", u_min, "must be < u_max = " + value_text(u_max));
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
