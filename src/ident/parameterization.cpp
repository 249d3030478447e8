#include "fesctl/ident/parameterization.hpp"

#include <cmath>

#include <fmt/format.h>

namespace fesctl::ident::detail {

int Parameterization::size() const {
  return orders.na + orders.nb + 1 + orders.nc + nd_free() + orders.nf;
}

namespace {
std::vector<double> monic_from(const Eigen::VectorXd& theta, Eigen::Index& pos, int n) {
  std::vector<double> c(static_cast<std::size_t>(n) + 1, 0.0);
  c[0] = 1.0;
  for (int i = 1; i <= n; ++i) c[static_cast<std::size_t>(i)] = theta(pos++);
  return c;
}
void put_monic(Eigen::VectorXd& theta, Eigen::Index& pos, const Polynomial& p, int n) {
  for (int i = 1; i <= n; ++i) theta(pos++) = p[i];
}
}  // namespace

PolynomialModel Parameterization::to_model(const Eigen::VectorXd& theta, double Ts_s) const {
  PolynomialModel m;
  m.structure = structure;
  m.nk = orders.nk;
  m.Ts_s = Ts_s;
  Eigen::Index pos = 0;
  m.A = Polynomial(monic_from(theta, pos, orders.na));
  std::vector<double> b(static_cast<std::size_t>(orders.nb) + 1);
  for (auto& bi : b) bi = theta(pos++);
  m.B = Polynomial(b);
  m.C = Polynomial(monic_from(theta, pos, orders.nc));
  m.D = fixed_D.empty() ? Polynomial(monic_from(theta, pos, orders.nd)) : Polynomial(fixed_D);
  m.F = Polynomial(monic_from(theta, pos, orders.nf));
  return m;
}

Eigen::VectorXd Parameterization::from_model(const PolynomialModel& m) const {
  Eigen::VectorXd theta(size());
  Eigen::Index pos = 0;
  put_monic(theta, pos, m.A, orders.na);
  for (int i = 0; i <= orders.nb; ++i) theta(pos++) = m.B[i];
  put_monic(theta, pos, m.C, orders.nc);
  put_monic(theta, pos, m.D, nd_free());
  put_monic(theta, pos, m.F, orders.nf);
  return theta;
}

std::vector<std::string> Parameterization::names() const {
  std::vector<std::string> n;
  for (int i = 1; i <= orders.na; ++i) n.push_back(fmt::format("a{}", i));
  for (int i = 0; i <= orders.nb; ++i) n.push_back(fmt::format("b{}", i));
  for (int i = 1; i <= orders.nc; ++i) n.push_back(fmt::format("c{}", i));
  for (int i = 1; i <= nd_free(); ++i) n.push_back(fmt::format("d{}", i));
  for (int i = 1; i <= orders.nf; ++i) n.push_back(fmt::format("f{}", i));
  return n;
}

CoefficientStd Parameterization::std_dev(const Eigen::MatrixXd& cov) const {
  CoefficientStd s;
  Eigen::Index pos = 0;
  auto take = [&](std::vector<double>& out, int leading_fixed, int n) {
    out.assign(static_cast<std::size_t>(leading_fixed), 0.0);
    for (int i = 0; i < n; ++i, ++pos) out.push_back(std::sqrt(std::max(cov(pos, pos), 0.0)));
  };
  take(s.A, 1, orders.na);
  take(s.B, 0, orders.nb + 1);
  take(s.C, 1, orders.nc);
  if (fixed_D.empty()) {
    take(s.D, 1, orders.nd);
  } else {
    s.D.assign(fixed_D.size(), 0.0);
  }
  take(s.F, 1, orders.nf);
  return s;
}

}  // namespace fesctl::ident::detail
