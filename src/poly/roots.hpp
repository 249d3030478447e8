#pragma once
// Roots of an ordinary polynomial in z, coefficients highest power first
// (c_0 z^m + c_1 z^(m-1) + ... + c_m, c_0 != 0): the eigenvalues of the balanced
// companion matrix (Eigen's real Schur form), each polished by Newton steps on the
// polynomial itself. Complex roots are returned as exact conjugate pairs.
#include <vector>

#include "fesctl/poly/polynomial.hpp"

namespace fesctl::poly {

/// All m roots, sorted by decreasing modulus (a conjugate pair: positive imaginary part
/// first). Throws std::invalid_argument when c_0 == 0 or a coefficient is not finite.
std::vector<Complex> polynomial_roots_descending(const std::vector<double>& coeffs_highest_first);

/// max over roots of |p(z)| / sum_i |c_i| |z|^(m-i): the backward error of the roots.
double roots_backward_error(const std::vector<double>& coeffs_highest_first,
                            const std::vector<Complex>& roots);

}  // namespace fesctl::poly
