#pragma once
// Reference model and pre-filter (Schauer thesis §2.3.7).
//
//   H_r = (A_r(1)/B-(1)) q^-nk B- / A_r                                       (2.51)
// Complete separation (A_r not a factor of Ā_cl):
//   B_t/A_t = (Ā_cl A+ / A_r) (A_r(1)/B-(1))                                    (2.53)
// Incomplete separation (Ā_cl = A_r A_o):
//   B_t/A_t = A_o A+ (A_r(1)/B-(1)) / 1                                         (2.54)
// Both are computed from the full closed-loop polynomial as B_t = (A_cl / (B+ [A_r]))
// (A_r(1)/B-(1)), which also covers LQG (A_cl = D_c C). T_r = H_r then has unity gain.
#include "fesctl/poly/polynomial.hpp"

namespace fesctl::design {

struct Prefilter {
  poly::Polynomial B_t;
  poly::Polynomial A_t;
  double gamma = 1.0;          ///< A_r(1)/B-(1)
  poly::Polynomial H_r_num;    ///< gamma q^-nk B-
  poly::Polynomial H_r_den;    ///< A_r
};

/// A_r_is_factor selects (2.54). Throws std::invalid_argument when B-(1) = 0 (a plant zero at
/// z = 1 makes unity reference gain impossible) or A_r does not divide A_cl for (2.54).
Prefilter design_prefilter(const poly::Polynomial& A_cl, const poly::Polynomial& B_plus,
                           const poly::Polynomial& B_minus_delayed, const poly::Polynomial& A_r,
                           bool A_r_is_factor);

}  // namespace fesctl::design
