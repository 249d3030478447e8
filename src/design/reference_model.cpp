#include "fesctl/design/reference_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fesctl/design/polynomial_tools.hpp"

namespace fesctl::design {

Prefilter design_prefilter(const poly::Polynomial& A_cl, const poly::Polynomial& B_plus,
                           const poly::Polynomial& B_minus_delayed, const poly::Polynomial& A_r,
                           bool A_r_is_factor) {
  const double b1 = B_minus_delayed.sum();
  if (std::abs(b1) < 1e-300 || !std::isfinite(b1)) {
    throw std::invalid_argument("reference model: B-(1) = " + std::to_string(b1) +
                                " (plant zero at z = 1); unity reference gain (2.51) is impossible");
  }
  Prefilter p;
  p.gamma = A_r.sum() / b1;  // (2.51)
  p.H_r_num = B_minus_delayed * p.gamma;
  p.H_r_den = A_r;
  poly::Polynomial acl_bar = exact_divide(A_cl, B_plus, "pre-filter: A_cl / B+");
  if (A_r_is_factor) {
    p.B_t = cleaned(exact_divide(acl_bar, A_r, "pre-filter (2.54): Ā_cl A+ / A_r") * p.gamma);  // (2.54)
    p.A_t = poly::Polynomial{1.0};
  } else {
    p.B_t = cleaned(acl_bar * p.gamma);  // (2.53)
    p.A_t = A_r;
  }
  return p;
}

}  // namespace fesctl::design
