#include "fesctl/ident/filtering.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace fesctl::ident::detail {

std::vector<double> filter(const std::vector<double>& num, const std::vector<double>& den,
                           const std::vector<double>& x) {
  if (den.empty() || den[0] == 0.0) throw std::invalid_argument("filter: den[0] must be nonzero");
  const std::size_t n = x.size();
  std::vector<double> y(n, 0.0);
  const double d0 = den[0];
  const std::size_t nb = num.size();
  const std::size_t na = den.size();
  // The first samples see fewer past values; past them the sums have fixed length. A monic
  // denominator skips the division (acc / 1 == acc, the same numbers).
  const std::size_t head = std::min(n, std::max(nb, na));
  for (std::size_t t = 0; t < head; ++t) {
    double acc = 0.0;
    const std::size_t jb = std::min(nb, t + 1);
    for (std::size_t j = 0; j < jb; ++j) acc += num[j] * x[t - j];
    const std::size_t ja = std::min(na, t + 1);
    for (std::size_t j = 1; j < ja; ++j) acc -= den[j] * y[t - j];
    y[t] = acc / d0;
  }
  const double* b = num.data();
  const double* a = den.data();
  auto steady = [&](auto finish) {
    for (std::size_t t = head; t < n; ++t) {
      double acc = 0.0;
      for (std::size_t j = 0; j < nb; ++j) acc += b[j] * x[t - j];
      for (std::size_t j = 1; j < na; ++j) acc -= a[j] * y[t - j];
      y[t] = finish(acc);
    }
  };
  if (d0 == 1.0)
    steady([](double acc) { return acc; });
  else
    steady([d0](double acc) { return acc / d0; });
  return y;
}

std::vector<double> filter_valid(const std::vector<double>& fir, const std::vector<double>& den,
                                 const std::vector<double>& x, std::size_t valid_from) {
  std::vector<double> s = filter(fir, {1.0}, x);
  for (std::size_t t = 0; t < valid_from && t < s.size(); ++t) s[t] = 0.0;
  return filter({1.0}, den, s);
}

std::vector<double> delayed(const std::vector<double>& x, int k) {
  std::vector<double> out(x.size(), 0.0);
  const auto ks = static_cast<std::size_t>(std::max(k, 0));
  for (std::size_t t = ks; t < x.size(); ++t) out[t] = x[t - ks];
  return out;
}

std::vector<double> multiply(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) return {0.0};
  std::vector<double> c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

std::vector<double> impulse_response(const std::vector<double>& num,
                                     const std::vector<double>& den, std::size_t n) {
  std::vector<double> impulse(n, 0.0);
  if (n > 0) impulse[0] = 1.0;
  return filter(num, den, impulse);
}

namespace {
std::vector<std::complex<double>> roots_of_monic(const std::vector<double>& p) {
  std::size_t n = p.size();
  while (n > 1 && p[n - 1] == 0.0) --n;
  const std::size_t deg = n - 1;
  if (deg == 0) return {};
  // Companion matrix of z^deg + p1 z^(deg-1) + ... + p_deg.
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(deg),
                                               static_cast<Eigen::Index>(deg));
  for (std::size_t j = 0; j < deg; ++j) comp(0, static_cast<Eigen::Index>(j)) = -p[j + 1] / p[0];
  for (std::size_t i = 1; i < deg; ++i)
    comp(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i - 1)) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(comp, false);
  const Eigen::VectorXcd& ev = es.eigenvalues();
  return std::vector<std::complex<double>>(ev.data(), ev.data() + ev.size());
}
}  // namespace

double max_root_radius(const std::vector<double>& monic) {
  double r = 0.0;
  for (const auto& z : roots_of_monic(monic)) r = std::max(r, std::abs(z));
  return r;
}

std::vector<double> reflect_into_disc(const std::vector<double>& monic, double radius) {
  std::vector<std::complex<double>> roots = roots_of_monic(monic);
  bool changed = false;
  for (auto& z : roots) {
    const double a = std::abs(z);
    if (a > radius) {
      z = radius * radius / std::conj(z);
      changed = true;
    }
  }
  if (!changed) return monic;
  // Rebuild prod (1 - z_i q^-1); pairs stay conjugate, so the imaginary parts cancel.
  std::vector<std::complex<double>> c{1.0};
  for (const auto& z : roots) {
    std::vector<std::complex<double>> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= z * c[i];
    }
    c = std::move(next);
  }
  std::vector<double> out(monic.size(), 0.0);
  for (std::size_t i = 0; i < c.size() && i < out.size(); ++i) out[i] = c[i].real() * monic[0];
  return out;
}

}  // namespace fesctl::ident::detail
