#include "fesctl/design/rst_polynomials.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fesctl/design/polynomial_tools.hpp"
#include "fesctl/poly/algebra.hpp"

namespace fesctl::design {

void RstPolynomials::validate() const {
  // Schur-Cohn instead of roots: validate() runs on every redesign in the loop.
  const bool aw_stable = A_aw[0] != 0.0 && poly::strictly_stable(A_aw);
  if (std::abs(R[0] - 1.0) <= 1e-12 && std::abs(A_aw[0] - 1.0) <= 1e-12 && aw_stable && !std::isnan(u_min) &&
      !std::isnan(u_max) && u_min < u_max && Ts_s > 0.0 && std::isfinite(Ts_s)) {
    return;  // the message stream only on failure
  }
  std::ostringstream os;
  if (std::abs(R[0] - 1.0) > 1e-12) {
    os << "RST: R must be monic, r_0 = " << R[0];
  } else if (std::abs(A_aw[0] - 1.0) > 1e-12) {
    os << "RST: A_aw must be monic, a_aw0 = " << A_aw[0];
  } else if (!aw_stable) {
    os << "RST: the windup observer A_aw = " << A_aw.to_string() << " is not stable (max |z| = "
       << spectral_radius(A_aw.roots()) << ")";
  } else if (std::isnan(u_min) || std::isnan(u_max) || !(u_min < u_max)) {
    os << "RST: u_min = " << u_min << " must be < u_max = " << u_max;
  } else if (!(Ts_s > 0.0) || !std::isfinite(Ts_s)) {
    os << "RST: Ts_s = " << Ts_s << " must be > 0";
  } else {
    return;
  }
  throw std::invalid_argument(os.str());
}

}  // namespace fesctl::design
