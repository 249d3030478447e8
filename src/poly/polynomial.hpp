#pragma once
// Polynomials in the backward shift operator q^-1.
//
//   P(q^-1) = p_0 + p_1 q^-1 + ... + p_n q^-n,     coeffs() = {p_0, p_1, ..., p_n}
//
// Coefficients are stored lowest power of q^-1 first, exactly as the seeds write them
// (thesis (2.2)-(2.3)). The z-plane roots of P are the roots of z^n P(z^-1) =
// p_0 z^n + ... + p_n; a leading run of zero coefficients is a pure delay q^-k
// (roots "at infinity" in q^-1 terms) and is reported by delay(), not by roots().
//
// Design and identification code may allocate and throw; bad input (empty coefficient
// list, NaN/Inf) throws std::invalid_argument naming the value.
#include <boost/container/small_vector.hpp>
#include <complex>
#include <cstddef>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace fesctl::poly {

using Complex = std::complex<double>;

/// Coefficients stored in place up to this many (degree 15), on the heap beyond: the
/// polynomials of a design are short, and a design builds dozens of them, so keeping them off
/// the heap is most of what makes a redesign in the loop cheap.
inline constexpr std::size_t kInlineCoefficients = 16;
using Coefficients = boost::container::small_vector<double, kInlineCoefficients>;

class Polynomial {
 public:
  /// The zero polynomial (degree -1, one zero coefficient stored).
  Polynomial();
  /// From coefficients, lowest power of q^-1 first. Throws on an empty list or NaN/Inf.
  explicit Polynomial(std::span<const double> coeffs_lowest_first);
  explicit Polynomial(const std::vector<double>& coeffs_lowest_first)
      : Polynomial(std::span<const double>(coeffs_lowest_first)) {}
  explicit Polynomial(Coefficients coeffs_lowest_first);
  Polynomial(std::initializer_list<double> coeffs_lowest_first);

  /// The constant polynomial c.
  static Polynomial constant(double c);
  /// q^-k (k >= 0).
  static Polynomial delay(int k);
  /// prod_i (1 - z_i q^-1) * gain, from z-plane roots; complex roots must come in
  /// conjugate pairs (checked to 1e-9 relative), the result is real.
  static Polynomial from_roots(const std::vector<Complex>& roots_z, double gain = 1.0);
  /// The most coefficients parse() takes: text is written by hand; a longer list is a
  /// mistake that would only make root finding run for minutes.
  static constexpr std::size_t kMaxParsedCoefficients = 200;
  /// Parses "1 -0.985", "1, -0.985" or "[1 -0.985]"; throws naming the bad token, an empty
  /// field ("1,,2") or more than kMaxParsedCoefficients coefficients.
  static Polynomial parse(const std::string& text);

  /// Degree after trimming exact trailing zeros; -1 for the zero polynomial.
  int degree() const;
  /// Number of stored coefficients (>= 1).
  int size() const { return static_cast<int>(c_.size()); }
  /// p_i, or 0 beyond the stored coefficients (i >= 0).
  double operator[](int i) const;
  const Coefficients& coeffs() const { return c_; }
  /// The coefficients as a std::vector (a copy), for code that keeps or serialises them.
  std::vector<double> coefficient_vector() const { return {c_.begin(), c_.end()}; }
  /// A view of the coefficients (no copy).
  std::span<const double> coefficient_span() const { return {c_.data(), c_.size()}; }
  bool is_zero() const;
  /// Number of leading zero coefficients (the delay q^-k factor); 0 for the zero poly.
  int delay_order() const;

  /// Copy with trailing coefficients |p_i| <= tol * max|p| removed (keeps at least one).
  Polynomial trimmed(double relative_tol = 0.0) const;
  /// P(q^-1) q^-k for k >= 0; drops the first -k coefficients for k < 0 (they must be 0).
  Polynomial shifted(int k) const;
  /// Coefficients divided by p_0 (throws if p_0 == 0).
  Polynomial monic() const;
  /// q^-n P(q): the coefficient list reversed (n = degree()). The "reciprocal" P* used
  /// with a shift in (2.44)-(2.46).
  Polynomial reciprocal() const;

  /// P evaluated at q^-1 = x.
  Complex evaluate(Complex q_inv) const;
  double evaluate(double q_inv) const;
  /// P(e^{-j omega Ts}): frequency response of the polynomial.
  Complex at_frequency(double omega_rad_s, double Ts_s) const;
  /// P(1): the static gain.
  double sum() const;

  /// z-plane roots of z^(n-k) P(z^-1)/q^-k (delay factor removed), via the companion
  /// matrix eigenvalues (Eigen), polished by Newton steps. Empty for constants.
  std::vector<Complex> roots() const;

  Polynomial& operator+=(const Polynomial& o);
  Polynomial& operator-=(const Polynomial& o);
  Polynomial& operator*=(const Polynomial& o);
  Polynomial& operator*=(double s);

  std::string to_string() const;

 private:
  Coefficients c_;
};

Polynomial operator+(Polynomial a, const Polynomial& b);
Polynomial operator-(Polynomial a, const Polynomial& b);
Polynomial operator-(Polynomial a);
Polynomial operator*(const Polynomial& a, const Polynomial& b);
Polynomial operator*(Polynomial a, double s);
Polynomial operator*(double s, Polynomial a);
/// Coefficient-wise equality within an absolute tolerance (missing coefficients are 0).
bool approx_equal(const Polynomial& a, const Polynomial& b, double tol);

/// Polynomial division a = q b + r with deg r < deg b (in powers of q^-1, high-degree end).
struct DivisionResult {
  Polynomial quotient;
  Polynomial remainder;
};
DivisionResult divide(const Polynomial& a, const Polynomial& b);

}  // namespace fesctl::poly
