#include "fesctl/poly/polynomial.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fesctl/poly/roots.hpp"

namespace fesctl::poly {

namespace {

void check_finite(const Coefficients& c) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c[i])) {
      std::ostringstream os;
      os << "polynomial coefficient p_" << i << " = " << c[i] << " is not finite";
      throw std::invalid_argument(os.str());
    }
  }
}

double max_abs(const Coefficients& c) {
  double m = 0.0;
  for (double v : c) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace

Polynomial::Polynomial() : c_{0.0} {}

Polynomial::Polynomial(Coefficients coeffs_lowest_first) : c_(std::move(coeffs_lowest_first)) {
  if (c_.empty()) throw std::invalid_argument("polynomial: empty coefficient list");
  check_finite(c_);
}

Polynomial::Polynomial(std::span<const double> coeffs_lowest_first)
    : Polynomial(Coefficients(coeffs_lowest_first.begin(), coeffs_lowest_first.end())) {}

Polynomial::Polynomial(std::initializer_list<double> coeffs_lowest_first)
    : Polynomial(Coefficients(coeffs_lowest_first)) {}

Polynomial Polynomial::constant(double c) { return Polynomial(Coefficients{c}); }

Polynomial Polynomial::delay(int k) {
  if (k < 0) throw std::invalid_argument("Polynomial::delay: k = " + std::to_string(k) + " < 0");
  Coefficients c(static_cast<std::size_t>(k) + 1, 0.0);
  c.back() = 1.0;
  return Polynomial(std::move(c));
}

Polynomial Polynomial::from_roots(const std::vector<Complex>& roots_z, double gain) {
  if (!std::isfinite(gain)) throw std::invalid_argument("from_roots: gain is not finite");
  // Real first- and second-order factors: a real root r gives (1 - r q^-1), a conjugate pair
  // z, conj(z) gives (1 - 2 Re z q^-1 + |z|^2 q^-2), so the product is real by construction.
  struct Factor {
    Complex root;  // representative (imag >= 0)
    double c1, c2;
    int order;
  };
  std::vector<Factor> factors;
  factors.reserve(roots_z.size());
  std::vector<bool> used(roots_z.size(), false);
  for (std::size_t i = 0; i < roots_z.size(); ++i) {
    const Complex z = roots_z[i];
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) {
      std::ostringstream os;
      os << "from_roots: root " << z << " is not finite";
      throw std::invalid_argument(os.str());
    }
  }
  for (std::size_t i = 0; i < roots_z.size(); ++i) {
    if (used[i]) continue;
    const Complex z = roots_z[i];
    used[i] = true;
    if (z.imag() == 0.0) {
      factors.push_back({z, -z.real(), 0.0, 1});
      continue;
    }
    // Partner: the unused root nearest to conj(z).
    std::size_t best = roots_z.size();
    double best_d = 0.0;
    for (std::size_t j = 0; j < roots_z.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(roots_z[j] - std::conj(z));
      if (best == roots_z.size() || d < best_d) {
        best = j;
        best_d = d;
      }
    }
    if (best == roots_z.size() || best_d > 1e-9 * std::max(1.0, std::abs(z))) {
      std::ostringstream os;
      os << "from_roots: complex root " << z << " has no conjugate partner";
      throw std::invalid_argument(os.str());
    }
    used[best] = true;
    const Complex m = 0.5 * (z + std::conj(roots_z[best]));
    factors.push_back({Complex(m.real(), std::abs(m.imag())), -2.0 * m.real(), std::norm(m), 2});
  }
  // Leja ordering of the factors keeps the partial products from growing (important at
  // degree 80, e.g. the roots of unity of 1 - q^-75).
  for (std::size_t k = 0; k + 1 < factors.size(); ++k) {
    std::size_t pick = k;
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t j = k; j < factors.size(); ++j) {
      double score = 0.0;
      if (k == 0) {
        score = std::abs(factors[j].root);
      } else {
        for (std::size_t i = 0; i < k; ++i) {
          score += std::log(std::abs(factors[j].root - factors[i].root) + 1e-300) +
                   std::log(std::abs(factors[j].root - std::conj(factors[i].root)) + 1e-300);
        }
      }
      if (score > best) {
        best = score;
        pick = j;
      }
    }
    std::swap(factors[k], factors[pick]);
  }
  Coefficients c{1.0};
  c.reserve(roots_z.size() + 1);
  for (const Factor& f : factors) {
    c.resize(c.size() + static_cast<std::size_t>(f.order), 0.0);
    for (std::size_t i = c.size() - 1; i > 0; --i) {
      c[i] += f.c1 * c[i - 1];
      if (f.order == 2 && i > 1) c[i] += f.c2 * c[i - 2];
    }
  }
  for (double& v : c) v *= gain;
  return Polynomial(std::move(c));
}

Polynomial Polynomial::parse(const std::string& text) {
  // Coefficients are separated by blanks and/or one ',' or ';' ("1 -0.9", "1, -0.9",
  // "[1; -0.9]"); an empty field ("1,,2", "1,") is refused, never skipped, and so is
  // anything strtod alone would take that is not a decimal number (hex floats, inf, nan).
  std::vector<std::string> tokens;
  std::string token;
  bool separator_pending = false;  // a ',' or ';' was seen since the last coefficient
  auto empty_field = [&] {
    return std::invalid_argument("polynomial \"" + text + "\": empty coefficient between separators");
  };
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const char ch = i < text.size() ? text[i] : ' ';
    const bool blank = ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '[' || ch == ']';
    const bool comma = ch == ',' || ch == ';';
    if (!blank && !comma) {
      token += ch;
      continue;
    }
    if (!token.empty()) {
      tokens.push_back(token);
      token.clear();
      separator_pending = false;
    }
    if (comma) {
      if (separator_pending || tokens.empty()) throw empty_field();
      separator_pending = true;
    }
  }
  if (separator_pending) throw empty_field();
  if (tokens.size() > kMaxParsedCoefficients) {
    throw std::invalid_argument("polynomial \"" + text.substr(0, 40) +
                                "...\": " + std::to_string(tokens.size()) + " coefficients, at most " +
                                std::to_string(kMaxParsedCoefficients));
  }
  Coefficients c;
  for (const std::string& t : tokens) {
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || t.find_first_of("xX") != std::string::npos) {
      std::string message = "polynomial \"";
      message.append(text).append("\": bad coefficient \"").append(t).append("\"");
      throw std::invalid_argument(message);
    }
    if (!std::isfinite(v)) {
      std::string message = "polynomial \"";
      message.append(text).append("\": coefficient \"").append(t).append("\" is not finite");
      throw std::invalid_argument(message);
    }
    c.push_back(v);
  }
  if (c.empty()) throw std::invalid_argument("polynomial \"" + text + "\": no coefficients");
  return Polynomial(std::move(c));
}

int Polynomial::degree() const {
  for (int i = size() - 1; i >= 0; --i) {
    if (c_[static_cast<std::size_t>(i)] != 0.0) return i;
  }
  return -1;
}

double Polynomial::operator[](int i) const {
  if (i < 0) throw std::out_of_range("Polynomial: negative coefficient index " + std::to_string(i));
  return i < size() ? c_[static_cast<std::size_t>(i)] : 0.0;
}

bool Polynomial::is_zero() const { return degree() < 0; }

int Polynomial::delay_order() const {
  if (is_zero()) return 0;
  int k = 0;
  while (c_[static_cast<std::size_t>(k)] == 0.0) ++k;
  return k;
}

Polynomial Polynomial::trimmed(double relative_tol) const {
  const double limit = relative_tol * max_abs(c_);
  std::size_t n = c_.size();
  while (n > 1 && std::abs(c_[n - 1]) <= limit) --n;
  return Polynomial(Coefficients(c_.begin(), c_.begin() + static_cast<std::ptrdiff_t>(n)));
}

Polynomial Polynomial::shifted(int k) const {
  if (k >= 0) {
    Coefficients c(static_cast<std::size_t>(k), 0.0);
    c.insert(c.end(), c_.begin(), c_.end());
    return Polynomial(std::move(c));
  }
  const int drop = -k;
  for (int i = 0; i < drop && i < size(); ++i) {
    if (c_[static_cast<std::size_t>(i)] != 0.0) {
      std::ostringstream os;
      os << "Polynomial::shifted(" << k << "): coefficient p_" << i << " = "
         << c_[static_cast<std::size_t>(i)] << " is not zero (would make the polynomial non-causal)";
      throw std::invalid_argument(os.str());
    }
  }
  if (drop >= size()) return Polynomial();
  return Polynomial(Coefficients(c_.begin() + drop, c_.end()));
}

Polynomial Polynomial::monic() const {
  if (c_[0] == 0.0) throw std::invalid_argument("Polynomial::monic: p_0 = 0 (" + to_string() + ")");
  Polynomial p = *this;
  const double p0 = c_[0];
  for (double& v : p.c_) v /= p0;
  p.c_[0] = 1.0;
  return p;
}

Polynomial Polynomial::reciprocal() const {
  const int n = degree();
  if (n < 0) return Polynomial();
  Coefficients c(c_.begin(), c_.begin() + n + 1);
  std::reverse(c.begin(), c.end());
  return Polynomial(std::move(c));
}

Complex Polynomial::evaluate(Complex q_inv) const {
  Complex acc(0.0, 0.0);
  for (std::size_t i = c_.size(); i-- > 0;) acc = acc * q_inv + c_[i];
  return acc;
}

double Polynomial::evaluate(double q_inv) const {
  double acc = 0.0;
  for (std::size_t i = c_.size(); i-- > 0;) acc = acc * q_inv + c_[i];
  return acc;
}

Complex Polynomial::at_frequency(double omega_rad_s, double Ts_s) const {
  return evaluate(std::polar(1.0, -omega_rad_s * Ts_s));
}

double Polynomial::sum() const {
  double s = 0.0;
  for (double v : c_) s += v;
  return s;
}

std::vector<Complex> Polynomial::roots() const {
  const int n = degree();
  if (n <= 0) return {};
  const int k = delay_order();
  // z^(n-k) P(z^-1) q^k = p_k z^(n-k) + ... + p_n: coefficients in descending powers of z.
  std::vector<double> desc(c_.begin() + k, c_.begin() + n + 1);
  return polynomial_roots_descending(desc);
}

Polynomial& Polynomial::operator+=(const Polynomial& o) {
  if (o.c_.size() > c_.size()) c_.resize(o.c_.size(), 0.0);
  for (std::size_t i = 0; i < o.c_.size(); ++i) c_[i] += o.c_[i];
  return *this;
}

Polynomial& Polynomial::operator-=(const Polynomial& o) {
  if (o.c_.size() > c_.size()) c_.resize(o.c_.size(), 0.0);
  for (std::size_t i = 0; i < o.c_.size(); ++i) c_[i] -= o.c_[i];
  return *this;
}

Polynomial& Polynomial::operator*=(const Polynomial& o) {
  Coefficients r(c_.size() + o.c_.size() - 1, 0.0);
  for (std::size_t i = 0; i < c_.size(); ++i) {
    const double a = c_[i];
    if (a == 0.0) continue;
    for (std::size_t j = 0; j < o.c_.size(); ++j) r[i + j] += a * o.c_[j];
  }
  c_ = std::move(r);
  return *this;
}

Polynomial& Polynomial::operator*=(double s) {
  if (!std::isfinite(s)) throw std::invalid_argument("Polynomial *= non-finite scalar");
  for (double& v : c_) v *= s;
  return *this;
}

std::string Polynomial::to_string() const {
  std::ostringstream os;
  os.precision(10);
  bool first = true;
  for (std::size_t i = 0; i < c_.size(); ++i) {
    const double v = c_[i];
    if (v == 0.0 && c_.size() > 1) continue;
    if (!first) os << (v < 0 ? " - " : " + ");
    else if (v < 0) os << "-";
    const double a = std::abs(v);
    if (i == 0 || a != 1.0) os << a;
    if (i > 0) {
      if (a != 1.0) os << " ";
      os << "q^-" << i;
    }
    first = false;
  }
  if (first) os << "0";
  return os.str();
}

Polynomial operator+(Polynomial a, const Polynomial& b) { return a += b; }
Polynomial operator-(Polynomial a, const Polynomial& b) { return a -= b; }
Polynomial operator-(Polynomial a) { return a *= -1.0; }
Polynomial operator*(const Polynomial& a, const Polynomial& b) {
  Polynomial r = a;
  r *= b;
  return r;
}
Polynomial operator*(Polynomial a, double s) { return a *= s; }
Polynomial operator*(double s, Polynomial a) { return a *= s; }

bool approx_equal(const Polynomial& a, const Polynomial& b, double tol) {
  const int n = std::max(a.size(), b.size());
  for (int i = 0; i < n; ++i) {
    if (!(std::abs(a[i] - b[i]) <= tol)) return false;
  }
  return true;
}

DivisionResult divide(const Polynomial& a, const Polynomial& b) {
  const int nb = b.degree();
  if (nb < 0) throw std::invalid_argument("divide: division by the zero polynomial");
  const int na = a.degree();
  if (na < nb) return {Polynomial(), a.trimmed()};
  Coefficients r(a.coeffs().begin(), a.coeffs().begin() + na + 1);
  Coefficients q(static_cast<std::size_t>(na - nb) + 1, 0.0);
  const double lead = b[nb];
  for (int i = na - nb; i >= 0; --i) {
    const auto top = static_cast<std::size_t>(i) + static_cast<std::size_t>(nb);
    const double f = r[top] / lead;
    q[static_cast<std::size_t>(i)] = f;
    for (int j = 0; j <= nb; ++j) r[static_cast<std::size_t>(i) + static_cast<std::size_t>(j)] -= f * b[j];
    r[top] = 0.0;
  }
  r.resize(nb > 0 ? static_cast<std::size_t>(nb) : 1u);
  if (nb == 0) r[0] = 0.0;
  return {Polynomial(std::move(q)), Polynomial(std::move(r))};
}

}  // namespace fesctl::poly
