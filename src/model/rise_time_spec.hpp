#pragma once
// Closed-loop / reference-model polynomials from a rise time, thesis (2.55)-(2.56).
//
//   first order   (2.55):  1 - e^{-Ts/t_r} q^-1
//   second order  (2.56):  1 - 2 e^{-w0 Ts} q^-1 + e^{-2 w0 Ts} q^-2,  w0 = 3.2 / t_r,
//                          the discrete equivalent (poles e^{-w0 Ts}) of the critically
//                          damped s^2 + 2 w0 s + w0^2.
//
// What "rise time" means differs between the two: in (2.55) t_r is the time constant of
// the first-order lag (63 % rise; the 10-90 % rise time is ln 9 t_r = 2.197 t_r), while
// in (2.56) the 10-90 % rise time of the critically damped pair is 3.358/w0 = 1.049 t_r.
// Both formulas are implemented exactly as printed; see docs/poly-model.md.
#include "fesctl/poly/polynomial.hpp"

namespace fesctl::model {

/// (2.55). Throws std::invalid_argument naming t_r or Ts when not positive and finite.
poly::Polynomial first_order_from_rise_time(double rise_time_s, double Ts_s);
/// (2.56).
poly::Polynomial second_order_from_rise_time(double rise_time_s, double Ts_s);

}  // namespace fesctl::model
