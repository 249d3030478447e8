#include "fesctl/ident/arx.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "fesctl/ident/filtering.hpp"
#include "fesctl/ident/parameterization.hpp"
#include "fesctl/ident/validation.hpp"

namespace fesctl::ident {

namespace {

// Rows t = t0..N-1 of phi(t) = [-s(t-1)..-s(t-na), u(t-nk)..u(t-nk-nb)] for a signal s
// (y for the regression, the simulated output for the instruments).
Eigen::MatrixXd regressors(const std::vector<double>& s, const std::vector<double>& u,
                           const ModelOrders& o, std::size_t t0) {
  const std::size_t n = s.size();
  const auto rows = static_cast<Eigen::Index>(n - t0);
  Eigen::MatrixXd phi(rows, o.na + o.nb + 1);
  for (std::size_t t = t0; t < n; ++t) {
    const auto r = static_cast<Eigen::Index>(t - t0);
    Eigen::Index c = 0;
    for (int i = 1; i <= o.na; ++i) phi(r, c++) = -s[t - static_cast<std::size_t>(i)];
    for (int i = 0; i <= o.nb; ++i) phi(r, c++) = u[t - static_cast<std::size_t>(o.nk + i)];
  }
  return phi;
}

std::size_t first_row(const ModelOrders& o) {
  return static_cast<std::size_t>(std::max(o.na, o.nk + o.nb));
}

void check_length(const char* who, std::size_t n, std::size_t t0, int p) {
  const std::size_t need = t0 + 2 * static_cast<std::size_t>(p) + 10;
  if (n < need) {
    throw std::invalid_argument(fmt::format(
        "{}: {} samples are too few for {} parameters (need at least {})", who, n, p, need));
  }
}

Eigen::VectorXd tail(const std::vector<double>& y, std::size_t t0) {
  return Eigen::Map<const Eigen::VectorXd>(y.data() + t0, static_cast<Eigen::Index>(y.size() - t0));
}

Estimate make_estimate(const detail::Parameterization& par, const Dataset& data,
                       const Eigen::VectorXd& theta, const Eigen::MatrixXd& cov_unscaled,
                       double rss, std::size_t rows, const char* start) {
  Estimate est;
  est.theta = theta;
  const double s2 = rss / static_cast<double>(rows - static_cast<std::size_t>(theta.size()));
  est.covariance = s2 * cov_unscaled;
  est.model = par.to_model(theta, data.Ts_s());
  est.model.noise_variance = s2;
  est.std_dev = par.std_dev(est.covariance);
  est.parameter_names = par.names();
  est.loss = rss / static_cast<double>(rows);
  est.samples_used = rows;
  est.fit_percent = fit_percent(data.y(), est.model.simulate(data.u()));
  est.start = start;
  return est;
}

}  // namespace

namespace {

// Column-pivoting QR on Phi itself: the reference solution, and the one used when the
// normal equations are too poorly conditioned.
Estimate arx_qr(const Dataset& data, const ModelOrders& orders, const detail::Parameterization& par,
                std::size_t t0) {
  const Eigen::MatrixXd phi = regressors(data.y(), data.u(), orders, t0);
  const Eigen::VectorXd Y = tail(data.y(), t0);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(phi);
  if (qr.rank() < phi.cols()) {
    throw std::invalid_argument(fmt::format(
        "arx: the regression has rank {} < {} parameters: input '{}' is not persistently "
        "exciting of order {} (or the output is constant)",
        qr.rank(), phi.cols(), data.input().name, orders.nb + 1 + orders.na));
  }
  const Eigen::VectorXd theta = qr.solve(Y);
  const double rss = (Y - phi * theta).squaredNorm();
  const Eigen::MatrixXd gram = phi.transpose() * phi;
  const Eigen::MatrixXd inv =
      gram.ldlt().solve(Eigen::MatrixXd::Identity(gram.rows(), gram.cols()));
  return make_estimate(par, data, theta, inv, rss, static_cast<std::size_t>(Y.size()), "arx");
}

// Column c of Phi (rows t0..N-1) is a slice of y or u: -y[t0-i ..] or u[t0-nk-i ..].
struct RegressorColumn {
  const double* start;
  double sign;
};
std::vector<RegressorColumn> regressor_columns(const Dataset& data, const ModelOrders& o, std::size_t t0) {
  std::vector<RegressorColumn> cols;
  for (int i = 1; i <= o.na; ++i) cols.push_back({data.y().data() + t0 - static_cast<std::size_t>(i), -1.0});
  for (int i = 0; i <= o.nb; ++i)
    cols.push_back({data.u().data() + t0 - static_cast<std::size_t>(o.nk + i), 1.0});
  return cols;
}

// Reciprocal condition (1-norm estimate) below which the normal equations are left to QR:
// their solution loses about cond(D Phi^T Phi D) * eps relative, here at most ~1e-9.
constexpr double kMinNormalRcond = 1e-7;

}  // namespace

Estimate arx(const Dataset& data, const ModelOrders& orders, ArxSolver solver) {
  orders.validate(ModelStructure::arx);
  const detail::Parameterization par{ModelStructure::arx, orders, {}};
  const std::size_t t0 = first_row(orders);
  check_length("arx", data.size(), t0, par.size());
  if (solver == ArxSolver::qr) return arx_qr(data, orders, par, t0);
  // Normal equations Phi^T Phi theta = Phi^T Y without building Phi: every column is a
  // slice of y or u, so each entry is one (vectorised) dot product of two slices.
  const auto p = static_cast<Eigen::Index>(par.size());
  const auto rows = static_cast<Eigen::Index>(data.size() - t0);
  const std::vector<RegressorColumn> cols = regressor_columns(data, orders, t0);
  using Slice = Eigen::Map<const Eigen::VectorXd>;
  const Slice Y(data.y().data() + t0, rows);
  Eigen::MatrixXd gram(p, p);
  Eigen::VectorXd rhs(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const RegressorColumn& cj = cols[static_cast<std::size_t>(j)];
    const Slice sj(cj.start, rows);
    for (Eigen::Index i = 0; i <= j; ++i) {
      const RegressorColumn& ci = cols[static_cast<std::size_t>(i)];
      gram(i, j) = gram(j, i) = ci.sign * cj.sign * Slice(ci.start, rows).dot(sj);
    }
    rhs[j] = cj.sign * sj.dot(Y);
  }
  // Solved by Cholesky after scaling to a unit diagonal.
  const Eigen::ArrayXd diag = gram.diagonal().array();
  if (!(diag > 0.0).all() || !diag.allFinite())
    return arx_qr(data, orders, par, t0);  // a zero column: QR names it
  const Eigen::VectorXd scale = diag.rsqrt().matrix();
  const Eigen::MatrixXd scaled = scale.asDiagonal() * gram * scale.asDiagonal();
  const Eigen::LLT<Eigen::MatrixXd> llt(scaled);
  if (llt.info() != Eigen::Success || !(llt.rcond() >= kMinNormalRcond)) return arx_qr(data, orders, par, t0);
  const Eigen::VectorXd theta = scale.asDiagonal() * llt.solve(scale.asDiagonal() * rhs);
  // The residuals directly (not Y'Y - theta' Phi' Y, which cancels).
  Eigen::VectorXd r = Y;
  for (Eigen::Index i = 0; i < p; ++i) {
    const RegressorColumn& ci = cols[static_cast<std::size_t>(i)];
    r -= (ci.sign * theta[i]) * Slice(ci.start, rows);
  }
  const double rss = r.squaredNorm();
  const Eigen::MatrixXd inv =
      scale.asDiagonal() * llt.solve(Eigen::MatrixXd::Identity(p, p)) * scale.asDiagonal();
  return make_estimate(par, data, theta, inv, rss, static_cast<std::size_t>(rows), "arx");
}

Estimate iv(const Dataset& data, const ModelOrders& orders) {
  const Estimate first = arx(data, orders);
  const detail::Parameterization par{ModelStructure::arx, orders, {}};
  // Instruments: the noise-free output of the (stabilised) ARX model.
  const std::vector<double> a = detail::reflect_into_disc(first.model.A.coefficient_vector(), 0.99);
  const std::vector<double> x =
      detail::filter(first.model.B.coefficient_vector(), a, detail::delayed(data.u(), orders.nk));
  const std::size_t t0 = first_row(orders);
  const Eigen::MatrixXd phi = regressors(data.y(), data.u(), orders, t0);
  const Eigen::MatrixXd zeta = regressors(x, data.u(), orders, t0);
  const Eigen::VectorXd Y = tail(data.y(), t0);
  const Eigen::MatrixXd zphi = zeta.transpose() * phi;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(zphi);
  if (!lu.isInvertible()) {
    throw std::invalid_argument(fmt::format(
        "iv: instrument matrix is singular: input '{}' does not excite the model", data.input().name));
  }
  const Eigen::VectorXd theta = lu.solve(zeta.transpose() * Y);
  const double rss = (Y - phi * theta).squaredNorm();
  const Eigen::MatrixXd zphi_inv = lu.inverse();
  const Eigen::MatrixXd cov = zphi_inv * (zeta.transpose() * zeta) * zphi_inv.transpose();
  return make_estimate(par, data, theta, cov, rss, static_cast<std::size_t>(Y.size()), "iv");
}

}  // namespace fesctl::ident
