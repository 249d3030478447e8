#pragma once
// Two-sided (Laurent) polynomials in q: sum_{k=lo}^{hi} l_k q^-k, used for the spectral
// densities of LQG design, e.g. B(q^-1) S_d(q^-1) S_d(q) B(q) + rho A(q^-1) R_d(q^-1) R_d(q) A(q)
// (thesis (2.46)).
#include <vector>

#include "fesctl/poly/polynomial.hpp"

namespace fesctl::poly {

class LaurentPolynomial {
 public:
  /// coeffs[i] multiplies q^-(lowest_power + i).
  LaurentPolynomial(int lowest_power, std::vector<double> coeffs);
  /// The causal polynomial P(q^-1) seen as a Laurent polynomial.
  static LaurentPolynomial from_causal(const Polynomial& p);
  /// P(q^-1) P(q): symmetric, powers -n..n.
  static LaurentPolynomial para_product(const Polynomial& p);

  int lowest_power() const { return lo_; }
  int highest_power() const { return lo_ + static_cast<int>(c_.size()) - 1; }
  /// Coefficient of q^-k (0 outside the stored range).
  double operator[](int k) const;
  const std::vector<double>& coeffs() const { return c_; }
  /// True when l_k == l_-k within tol (relative to max |l|).
  bool is_symmetric(double relative_tol = 1e-12) const;
  /// Value at q = e^{j omega Ts}; real for a symmetric polynomial.
  Complex at_frequency(double omega_rad_s, double Ts_s) const;
  /// q^-lowest_power ... as a causal polynomial q^{-lo} L: requires nothing of lo.
  Polynomial shifted_to_causal() const;

  LaurentPolynomial& operator+=(const LaurentPolynomial& o);
  LaurentPolynomial& operator*=(double s);

 private:
  int lo_;
  std::vector<double> c_;
};

LaurentPolynomial operator+(LaurentPolynomial a, const LaurentPolynomial& b);
LaurentPolynomial operator*(LaurentPolynomial a, double s);
LaurentPolynomial operator*(const LaurentPolynomial& a, const LaurentPolynomial& b);

}  // namespace fesctl::poly
