#include "fesctl/poly/roots.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace fesctl::poly {

namespace {

// Horner: value and derivative of the polynomial at z.
template <typename T>
void horner(const std::vector<double>& c, T z, T& value, T& derivative) {
  value = T(c[0]);
  derivative = T(0);
  for (std::size_t i = 1; i < c.size(); ++i) {
    derivative = derivative * z + value;
    value = value * z + c[i];
  }
}

// sum |c_i| |z|^(m-i): the scale against which |p(z)| is a rounding-level quantity.
double horner_abs(const std::vector<double>& c, double r) {
  double acc = 0.0;
  for (double v : c) acc = acc * r + std::abs(v);
  return acc;
}

// Newton steps on p from an eigenvalue z. A step is kept only while |p| decreases. The
// polish is abandoned (z returned unchanged) for a root in a cluster: when the first step
// is not small against the distance to the nearest other root, or when the steps shrink
// only linearly (a multiple root). Moving the members of a cluster independently would
// destroy the collective backward stability of the eigenvalues.
template <typename T>
T newton_polish(const std::vector<double>& c, T z, double separation) {
  const T z0 = z;
  T value, derivative;
  horner(c, z, value, derivative);
  double best = std::abs(value);
  double previous_step = 0.0;
  for (int it = 0; it < 8 && best > 0.0; ++it) {
    if (derivative == T(0)) break;
    const T step = value / derivative;
    const double size = std::abs(step);
    if (it == 0 && size > separation / 8.0) return z0;
    if (it > 0 && size > 0.25 * previous_step &&
        size > 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(z))) {
      return z0;
    }
    previous_step = size;
    const T candidate = z - step;
    T v2, d2;
    horner(c, candidate, v2, d2);
    if (!(std::abs(v2) < best)) break;  // no progress: at rounding level
    z = candidate;
    value = v2;
    derivative = d2;
    best = std::abs(v2);
  }
  return z;
}

// Parlett-Reinsch balancing (powers of 2, exact): D^-1 M D with comparable row and column
// norms, which makes the eigenvalues of companion matrices of badly scaled polynomials
// much more accurate.
template <typename Mat>
void balance(Mat& m) {
  const Eigen::Index n = m.rows();
  const double radix = 2.0;
  bool converged = false;
  for (int sweep = 0; sweep < 100 && !converged; ++sweep) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(m(j, i));
        r += std::abs(m(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      double g = r / radix, f = 1.0;
      const double s = c + r;
      while (c < g) {
        f *= radix;
        c *= radix * radix;
      }
      g = r * radix;
      while (c > g) {
        f /= radix;
        c /= radix * radix;
      }
      if ((c + r) / f < 0.95 * s) {
        converged = false;
        m.row(i) /= f;
        m.col(i) *= f;
      }
    }
  }
}

// Roots of the monic quadratic w^2 + b w + c (c != 0): the cancellation-free formula
// q = -(h + sign(h) sqrt(h^2 - c)), h = b/2, roots q and c/q (Numerical Recipes §5.6). The
// naive (-b +- sqrt(b^2 - 4c))/2 loses the small root to cancellation when |b| >> |c|. The
// discriminant is formed as |h| sqrt(1 - (c/h)/h) when |h| > 1 so that h^2 cannot overflow.
void quadratic_roots(double b, double c, std::vector<Complex>& out) {
  const double h = 0.5 * b;
  const double ah = std::abs(h);
  const double d = ah > 1.0 ? 1.0 - (c / h) / h : h * h - c;  // sign of h^2 - c
  if (d >= 0.0) {
    const double sq = ah > 1.0 ? ah * std::sqrt(d) : std::sqrt(d);
    const double q = -(h + std::copysign(sq, h));
    out.emplace_back(q, 0.0);
    out.emplace_back(c / q, 0.0);
  } else {
    const double im = ah > 1.0 ? ah * std::sqrt(-d) : std::sqrt(-d);
    out.emplace_back(-h, im);
    out.emplace_back(-h, -im);
  }
}

// The companion eigenvalues of the monic cr (degree mm > 2), Newton-polished, into out. Mat is
// a dynamic Eigen matrix, with a fixed capacity for low degrees (no heap allocation there).
template <typename Mat>
void companion_roots(const std::vector<double>& cr, std::size_t mm, std::vector<Complex>& out) {
  // Companion matrix in upper Hessenberg form: first row -c_1..-c_m, ones below.
  Mat comp = Mat::Zero(static_cast<Eigen::Index>(mm), static_cast<Eigen::Index>(mm));
  for (std::size_t j = 0; j < mm; ++j) comp(0, static_cast<Eigen::Index>(j)) = -cr[j + 1];
  for (std::size_t i = 1; i < mm; ++i)
    comp(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i - 1)) = 1.0;
  balance(comp);
  const Eigen::EigenSolver<Mat> es(comp, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) {
    throw std::runtime_error("polynomial roots: companion eigenvalue iteration did not converge");
  }
  const auto& ev = es.eigenvalues();
  auto separation = [&](Eigen::Index i) {
    double d = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < ev.size(); ++j) {
      if (j != i) d = std::min(d, std::abs(ev(j) - ev(i)));
    }
    return d;
  };
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    const Complex z = ev(i);
    if (z.imag() == 0.0) {
      out.emplace_back(newton_polish<double>(cr, z.real(), separation(i)), 0.0);
    } else if (z.imag() > 0.0) {
      Complex p = newton_polish<Complex>(cr, z, separation(i));
      if (p.imag() <= 0.0) p = z;  // keep the pair structure
      out.push_back(p);
      out.push_back(std::conj(p));
    }
  }
}

}  // namespace

std::vector<Complex> polynomial_roots_descending(const std::vector<double>& c_in) {
  if (c_in.empty() || c_in[0] == 0.0) {
    throw std::invalid_argument("polynomial_roots_descending: leading coefficient is zero");
  }
  for (double v : c_in) {
    if (!std::isfinite(v)) throw std::invalid_argument("polynomial roots: coefficient is not finite");
  }
  const std::size_t m = c_in.size() - 1;
  if (m == 0) return {};
  std::vector<Complex> out;
  out.reserve(m);
  // Roots at z = 0 (trailing zeros) are exact.
  std::size_t zeros = 0;
  while (zeros < m && c_in[m - zeros] == 0.0) ++zeros;
  const std::size_t mm = m - zeros;
  // Scale z = 2^k w with 2^(k mm) ~ |c_mm / c_0| (exact: powers of two), then make it monic:
  // cr_i = c_i 2^(-k i) / c_0. Leading and trailing coefficient then have the same size, so
  // coefficients spanning the double range (1e-160 z^2 + z - 1: roots -1e160 and 1) neither
  // overflow in c_i / c_0 nor in the eigenvalue problem. ldexp avoids forming c_i / c_0.
  int k = 0;
  std::vector<double> cr(mm + 1);
  if (mm > 0) {
    const int e0 = std::ilogb(c_in[0]);
    k = static_cast<int>(std::lround(static_cast<double>(std::ilogb(c_in[mm]) - e0) / static_cast<double>(mm)));
    const double lead = std::ldexp(c_in[0], -e0);  // in [1, 2)
    for (std::size_t i = 0; i <= mm; ++i) {
      cr[i] = std::ldexp(c_in[i], -k * static_cast<int>(i) - e0) / lead;
      if (!std::isfinite(cr[i])) {
        std::ostringstream os;
        os << "polynomial roots: coefficients span more than the double range (c_" << i << " = " << c_in[i]
           << " against c_0 = " << c_in[0] << ")";
        throw std::range_error(os.str());
      }
    }
  }
  if (mm == 1) {
    out.emplace_back(-cr[1], 0.0);
  } else if (mm == 2) {
    quadratic_roots(cr[1], cr[2], out);
  } else if (mm > 2) {
    if (mm <= 16) {
      companion_roots<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 16, 16>>(cr, mm, out);
    } else {
      companion_roots<Eigen::MatrixXd>(cr, mm, out);
    }
  }
  // Undo the scaling z = 2^k w; a root beyond the double range is reported, not returned.
  for (Complex& z : out) {
    z = Complex(std::ldexp(z.real(), k), std::ldexp(z.imag(), k));
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) {
      std::ostringstream os;
      os.precision(17);
      os << "polynomial roots: a root is not finite (" << z.real() << " + " << z.imag()
         << "j) for coefficients starting " << c_in[0] << ", " << c_in[1];
      throw std::range_error(os.str());
    }
  }
  for (std::size_t i = 0; i < zeros; ++i) out.emplace_back(0.0, 0.0);
  std::sort(out.begin(), out.end(), [](const Complex& a, const Complex& b) {
    const double ma = std::abs(a), mb = std::abs(b);
    if (ma != mb) return ma > mb;
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  return out;
}

double roots_backward_error(const std::vector<double>& c, const std::vector<Complex>& roots) {
  double worst = 0.0;
  for (const Complex& z : roots) {
    Complex v, d;
    horner(c, z, v, d);
    const double scale = horner_abs(c, std::abs(z));
    worst = std::max(worst, scale > 0.0 ? std::abs(v) / scale : std::abs(v));
  }
  return worst;
}

}  // namespace fesctl::poly
