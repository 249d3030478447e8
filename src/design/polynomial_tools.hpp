#pragma once
// Small polynomial utilities the design steps share (all allocate; design time only).
#include <vector>

#include "fesctl/poly/polynomial.hpp"

namespace fesctl::design {

/// max_i |p_i|.
double max_abs_coeff(const poly::Polynomial& p);
/// a / b when b divides a; throws std::invalid_argument naming both (and the relative
/// remainder) when the remainder exceeds relative_tol * max|a|.
poly::Polynomial exact_divide(const poly::Polynomial& a, const poly::Polynomial& b, const char* what,
                              double relative_tol = 1e-7);
/// All z-plane roots of a that are also roots of b (within tol), each once per pairing.
std::vector<poly::Complex> shared_roots(const poly::Polynomial& a, const poly::Polynomial& b,
                                        double tol = 1e-6);
/// True when every root lies strictly inside |z| < 1.
bool all_inside_unit_circle(const std::vector<poly::Complex>& roots);
/// max |z| over the roots (0 for none).
double spectral_radius(const std::vector<poly::Complex>& roots);
/// The polynomial with trailing coefficients below relative_tol * max removed.
poly::Polynomial cleaned(const poly::Polynomial& p, double relative_tol = 1e-14);

}  // namespace fesctl::design
