#include "fesctl/poly/laurent.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesctl::poly {

LaurentPolynomial::LaurentPolynomial(int lowest_power, std::vector<double> coeffs)
    : lo_(lowest_power), c_(std::move(coeffs)) {
  if (c_.empty()) throw std::invalid_argument("LaurentPolynomial: empty coefficient list");
  for (std::size_t i = 0; i < c_.size(); ++i) {
    if (!std::isfinite(c_[i])) {
      std::ostringstream os;
      os << "LaurentPolynomial: coefficient of q^-" << (lo_ + static_cast<int>(i)) << " = " << c_[i]
         << " is not finite";
      throw std::invalid_argument(os.str());
    }
  }
}

LaurentPolynomial LaurentPolynomial::from_causal(const Polynomial& p) {
  return LaurentPolynomial(0, p.coefficient_vector());
}

LaurentPolynomial LaurentPolynomial::para_product(const Polynomial& p) {
  const int n = std::max(p.degree(), 0);
  // r_k = sum_i p_i p_{i+k}: coefficient of q^-k in P(q^-1) P(q), symmetric in k.
  std::vector<double> c(static_cast<std::size_t>(2 * n + 1), 0.0);
  const auto center = static_cast<std::size_t>(n);
  for (int k = 0; k <= n; ++k) {
    double s = 0.0;
    for (int i = 0; i + k <= n; ++i) s += p[i] * p[i + k];
    const auto lag = static_cast<std::size_t>(k);
    c[center + lag] = s;
    c[center - lag] = s;
  }
  return LaurentPolynomial(-n, std::move(c));
}

double LaurentPolynomial::operator[](int k) const {
  const int i = k - lo_;
  if (i < 0 || i >= static_cast<int>(c_.size())) return 0.0;
  return c_[static_cast<std::size_t>(i)];
}

bool LaurentPolynomial::is_symmetric(double relative_tol) const {
  double m = 0.0;
  for (double v : c_) m = std::max(m, std::abs(v));
  const int extent = std::max(std::abs(lo_), std::abs(highest_power()));
  for (int k = 1; k <= extent; ++k) {
    if (std::abs((*this)[k] - (*this)[-k]) > relative_tol * m) return false;
  }
  return true;
}

Complex LaurentPolynomial::at_frequency(double omega_rad_s, double Ts_s) const {
  // sum_k l_k e^{-j omega Ts k}
  Complex acc(0.0, 0.0);
  const Complex x = std::polar(1.0, -omega_rad_s * Ts_s);
  for (std::size_t i = c_.size(); i-- > 0;) acc = acc * x + c_[i];
  return acc * std::polar(1.0, -omega_rad_s * Ts_s * lo_);
}

Polynomial LaurentPolynomial::shifted_to_causal() const { return Polynomial(c_); }

LaurentPolynomial& LaurentPolynomial::operator+=(const LaurentPolynomial& o) {
  const int lo = std::min(lo_, o.lo_);
  const int hi = std::max(highest_power(), o.highest_power());
  std::vector<double> c(static_cast<std::size_t>(hi - lo + 1), 0.0);
  for (int k = lo; k <= hi; ++k) c[static_cast<std::size_t>(k - lo)] = (*this)[k] + o[k];
  lo_ = lo;
  c_ = std::move(c);
  return *this;
}

LaurentPolynomial& LaurentPolynomial::operator*=(double s) {
  if (!std::isfinite(s)) throw std::invalid_argument("LaurentPolynomial *= non-finite scalar");
  for (double& v : c_) v *= s;
  return *this;
}

LaurentPolynomial operator+(LaurentPolynomial a, const LaurentPolynomial& b) { return a += b; }
LaurentPolynomial operator*(LaurentPolynomial a, double s) { return a *= s; }
LaurentPolynomial operator*(const LaurentPolynomial& a, const LaurentPolynomial& b) {
  std::vector<double> c(a.coeffs().size() + b.coeffs().size() - 1, 0.0);
  for (std::size_t i = 0; i < a.coeffs().size(); ++i)
    for (std::size_t j = 0; j < b.coeffs().size(); ++j) c[i + j] += a.coeffs()[i] * b.coeffs()[j];
  return LaurentPolynomial(a.lowest_power() + b.lowest_power(), std::move(c));
}

}  // namespace fesctl::poly
