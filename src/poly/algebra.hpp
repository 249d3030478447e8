#pragma once
// Factorisation, coprimeness, the Diophantine (Sylvester) equation and spectral
// factorisation: the polynomial tools of the thesis' 2-DOF design (chapter 2).
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fesctl/poly/laurent.hpp"
#include "fesctl/poly/polynomial.hpp"

namespace fesctl::poly {

/// P = gain * cancellable * rest, with cancellable monic (p_0 = 1) holding the roots
/// inside the region |z| < max_radius and damping ratio >= min_damping ("well damped",
/// thesis (2.23)-(2.24): A = A+ A-, B = B+ B-). rest carries the gain and the delay.
struct Factorization {
  Polynomial cancellable;  ///< A+ or B+: monic, well damped
  Polynomial rest;         ///< A- or B-
};
Factorization factor_well_damped(const Polynomial& p, double max_radius, double min_damping);
/// Roots with |z| < 1 - margin in .cancellable (monic), the others in .rest.
Factorization factor_stable(const Polynomial& p, double margin = 0.0);

/// Damping ratio of a discrete root z = exp(s Ts): zeta = -Re(s)/|s|; 1 for z in (0, 1).
double damping_ratio(Complex z);

/// True when every root of p (z-plane: of p_0 z^n + p_1 z^(n-1) + ... + p_n) lies strictly
/// inside |z| < 1. Decided without roots by the Schur-Cohn step-down recursion (the
/// reflection coefficients k_m = a_m of the monic step-down polynomials must all satisfy
/// |k_m| < 1; poly::roots_outside): O(n^2), no allocation up to degree kSchurCohnMaxDegree,
/// the roots beyond. Throws std::invalid_argument when p_0 = 0 (a delay factor: roots at
/// infinity in these terms).
bool strictly_stable(const Polynomial& p);

/// A root (z-plane) that a and b share within tol, if any (Theorem 2.3.2 (C4)).
std::optional<Complex> common_root(const Polynomial& a, const Polynomial& b, double tol = 1e-6);
bool coprime(const Polynomial& a, const Polynomial& b, double tol = 1e-6);

/// Thrown when A and B share a root, so that A R + B S = A_cl has no solution for a
/// general A_cl. what() names the root.
class NotCoprimeError : public std::invalid_argument {
 public:
  NotCoprimeError(Complex shared_root, const std::string& message);
  Complex shared_root() const { return root_; }

 private:
  Complex root_;
};

/// Minimal-degree solution of A R + B S = A_cl (thesis (2.30)-(2.41)).
/// Case deg A_cl <= deg A + deg B - 1 (2.39): deg R = deg B - 1, deg S = deg A - 1
/// (2.40)-(2.41); otherwise deg S = deg A - 1 (2.34) and deg R = deg A_cl - deg A (2.36).
/// B carries the plant delay (leading zeros). Solved through the Sylvester matrix (2.32)
/// with a column-pivoting QR; residual is max |A R + B S - A_cl| coefficient-wise.
/// After refinement the residual is checked: residual <= residual_tolerance, with
/// residual_tolerance = kDiophantineRelativeTolerance (max|A_cl| + max|A| max|R| + max|B| max|S|)
/// (a backward-stable solve gives a few eps times that scale at any condition); otherwise
/// NumericalAccuracyError names both numbers.
struct DiophantineSolution {
  Polynomial R;
  Polynomial S;
  double residual = 0.0;
  double residual_tolerance = 0.0;
  double condition_estimate = 0.0;  ///< of the Sylvester matrix
};
inline constexpr double kDiophantineRelativeTolerance = 1e-10;

/// A computed result that fails its own accuracy or stability check (a residual above its
/// tolerance, a "stable" factor with a root on or outside the unit circle). Not a property
/// of the data: the numbers could not be computed to the stated accuracy.
class NumericalAccuracyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
DiophantineSolution solve_diophantine(const Polynomial& A, const Polynomial& B,
                                      const Polynomial& A_cl);

/// Stable spectral factor D of a symmetric Laurent polynomial phi(q) = phi(q^-1) > 0 on
/// the unit circle: D(q^-1) D(q) = phi, all roots of D strictly inside |z| < 1, d_0 > 0
/// (thesis (2.46)). Throws std::invalid_argument when phi is not symmetric, and
/// UnitCircleRootError when phi has roots on |z| = 1 (phi vanishes on the circle to rounding
/// level at the root's angle). The refined factor is checked: relative residual
/// <= kSpectralRelativeTolerance and every root strictly inside |z| < 1, else
/// NumericalAccuracyError (a factor whose roots are so close to the circle that they cannot
/// be computed, which is not the same as a root on it).
class UnitCircleRootError : public std::invalid_argument {
 public:
  UnitCircleRootError(Complex root, const std::string& message);
  Complex root() const { return root_; }

 private:
  Complex root_;
};
struct SpectralFactor {
  Polynomial D;
  double residual = 0.0;  ///< max |D D* - phi| coefficient-wise, relative to max |phi|
  double max_root_radius = 0.0;  ///< of D, checked < 1
};
inline constexpr double kSpectralRelativeTolerance = 1e-9;
SpectralFactor spectral_factorize(const LaurentPolynomial& phi);

}  // namespace fesctl::poly
