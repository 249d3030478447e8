#pragma once
// Polynomial LQG feedback design (Schauer thesis §2.3.6, Schauer et al., at 2002 §3.3).
//
// Minimises J = E{(S_d y)^2 + rho (R_d u)^2}                               (2.42)
// for the plant q^-nk B/A. The Hurwitz spectral factor D_c solves
//   D_c(q^-1) D_c(q) = B S_d S_d* B* + rho A R_d R_d* A*                   (2.46)
// and the closed-loop polynomial is A R_d R̄ + q^-nk B S_d S̄ = D_c C = A_cl (2.47),
// C being a design (observer) polynomial with deg C bounded by (2.48).
//
// Solution path: Theorem 2.3.2 — when (C3) C/A is proper (c_0 != 0; A is monic) and (C4)
// A R_d and B S_d are coprime, R̄, S̄ are the unique minimal solution of the single implied
// equation (2.47). Otherwise (pole/zero cancellation makes A R_d and B S_d share A+ B+)
// Theorem 2.3.1: the coupled equations (2.44)-(2.45)
//   q^-g D_c(q) S̄ + X A R_d = q^-g q^nk B(q) S_d(q) C                      (2.44)
//   q^-g D_c(q) R̄ - X q^-nk B S_d = rho q^-g A(q) R_d(q) C                (2.45)
// with deg X < g (X/(q^-g D_c(q)) strictly proper, (2.43)). (2.44) is one Diophantine
// equation in S̄, X; R̄ then follows from (2.47) by exact division and (2.45) is checked.
//
// Conditions are checked up front and a failure throws LqgConditionError naming the
// condition: (C1) no unstable common factor of A R_d and B S_d; (C2) every unstable factor of
// the disturbance polynomial D (when given) divides R_d or B S_d; (2.48) the degree of C.
#include <optional>
#include <stdexcept>
#include <string>

#include "fesctl/poly/polynomial.hpp"

namespace fesctl::design {

class LqgConditionError : public std::invalid_argument {
 public:
  LqgConditionError(std::string condition, const std::string& message)
      : std::invalid_argument(message), condition_(std::move(condition)) {}
  /// "C1", "C2", "C3" or "2.48".
  const std::string& condition() const { return condition_; }

 private:
  std::string condition_;
};

struct LqgProblem {
  poly::Polynomial A;          ///< plant denominator, monic
  poly::Polynomial B_delayed;  ///< q^-nk B
  poly::Polynomial Rd;         ///< R_d = R̄_d B+
  poly::Polynomial Sd;         ///< S_d = S̄_d A+
  double rho = 0.1;
  poly::Polynomial C{1.0};     ///< observer polynomial
  std::optional<poly::Polynomial> disturbance;  ///< D for (C2)
};

struct LqgSolution {
  poly::Polynomial Dc;      ///< spectral factor (2.46), d_0 > 0, roots inside |z| < 1
  poly::Polynomial R_bar;
  poly::Polynomial S_bar;
  poly::Polynomial A_cl;    ///< D_c C
  bool coupled = false;     ///< true: Theorem 2.3.1 (2.44)-(2.45); false: (2.47)
  int max_degree_C = 0;     ///< bound (2.48)
  double spectral_residual = 0.0;
  double residual = 0.0;    ///< max |A R_d R̄ + q^-nk B S_d S̄ - D_c C|, relative to max |A_cl|
};

/// Spectral factor D_c of (2.46). Throws LqgConditionError("C1") when the density has a
/// root on the unit circle (A R_d and B S_d share it).
poly::Polynomial lqg_spectral_factor(const poly::Polynomial& A, const poly::Polynomial& B_delayed,
                                     const poly::Polynomial& Rd, const poly::Polynomial& Sd,
                                     double rho, double* residual = nullptr);

/// deg(A R_d) + deg(q^-nk B S_d) - 1 - deg D_c  (2.48).
int lqg_max_observer_degree(const poly::Polynomial& A, const poly::Polynomial& B_delayed,
                            const poly::Polynomial& Rd, const poly::Polynomial& Sd,
                            const poly::Polynomial& Dc);

/// Solves the LQG problem; force_coupled uses Theorem 2.3.1 even where 2.3.2 applies
/// (the two must agree — a cross-check used by the tests).
LqgSolution solve_lqg(const LqgProblem& problem, bool force_coupled = false);

}  // namespace fesctl::design
