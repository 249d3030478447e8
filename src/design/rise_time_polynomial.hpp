#pragma once
// Closed-loop, observer and reference-model polynomials from a rise time (Schauer thesis
// (2.55)-(2.56), model/rise_time_spec.hpp), selected by order, with t_r = 0 for dead beat.
//
//   order 1:  1 - e^{-Ts/t_r} q^-1                                   (2.55)
//   order 2:  1 - 2 e^{-w0 Ts} q^-1 + e^{-2 w0 Ts} q^-2,  w0 = 3.2/t_r  (2.56)
//             (critically damped s^2 + 2 w0 s + w0^2, sampled)
//   t_r = 0:  1 (dead beat: all poles at the origin, as for the windup observer of §6.4)
#include "fesctl/poly/polynomial.hpp"

namespace fesctl::design {

/// Throws std::invalid_argument naming the value when rise_time_s < 0 or not finite,
/// Ts_s <= 0, or order is not 1 or 2.
poly::Polynomial rise_time_polynomial(double rise_time_s, double Ts_s, int order);

}  // namespace fesctl::design
