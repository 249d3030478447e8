#pragma once
// The Schur-Cohn count of a polynomial's roots outside a circle, without computing roots: the
// margins' gain interval (design/closed_loop_margins.cpp) and poly::strictly_stable use it.
#include <span>

namespace fesctl::poly {

/// The largest degree roots_outside() takes (its workspace lives on the stack).
inline constexpr int kSchurCohnMaxDegree = 64;

/// Roots z of z^n p(1/z) (p = sum p_i q^-i, leading zeros dropped as Polynomial::roots does)
/// with |z| >= radius, by the Schur-Cohn recursion on p(radius q^-1): stepping down with the
/// reflection coefficient k_m, the degree-m polynomial has as many roots inside as z times the
/// degree-(m-1) one when |k_m| < 1, and as many as the latter's reciprocal otherwise (Rouche).
/// -1 when a root lies on the circle (|k_m| = 1 numerically) or the degree does not fit.
int roots_outside(std::span<const double> p, double radius);

}  // namespace fesctl::poly
