#pragma once
// The RST controller a design hands to the run time (Schauer thesis §2.5):
//
//   R(q^-1) u(k) = T(q^-1) r(k) - S(q^-1) y(k)                              (2.69)
//
// with R monic (r_0 = 1), and the anti-windup form with observer polynomial A_aw (monic)
//
//   A_aw ū = T r - S y + (A_aw - R) u,   u = sat(ū) in [u_min, u_max]       (2.76)-(2.77)
//
// which coincides with (2.69) while the output does not saturate.
#include <limits>

#include "fesctl/poly/polynomial.hpp"

namespace fesctl::design {

struct RstPolynomials {
  poly::Polynomial R{1.0};
  poly::Polynomial S{0.0};
  poly::Polynomial T{0.0};
  poly::Polynomial A_aw{1.0};
  double u_min = -std::numeric_limits<double>::infinity();
  double u_max = std::numeric_limits<double>::infinity();
  double Ts_s = 1.0;
  /// Throws std::invalid_argument naming the field when r_0 != 1, a_aw0 != 1, A_aw has roots
  /// outside the unit circle, u_min >= u_max or Ts_s <= 0.
  void validate() const;
};

}  // namespace fesctl::design
