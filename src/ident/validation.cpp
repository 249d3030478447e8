#include "fesctl/ident/validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "fesctl/ident/statistics.hpp"

namespace fesctl::ident {

double fit_percent(const std::vector<double>& y, const std::vector<double>& y_hat,
                   std::size_t skip) {
  if (y.size() != y_hat.size()) {
    throw std::invalid_argument(fmt::format("fit_percent: y has {} samples, y_hat {}", y.size(),
                                            y_hat.size()));
  }
  if (skip + 2 > y.size()) {
    throw std::invalid_argument(fmt::format("fit_percent: skip {} leaves fewer than 2 of {} samples",
                                            skip, y.size()));
  }
  double mean = 0.0;
  for (std::size_t t = skip; t < y.size(); ++t) mean += y[t];
  mean /= static_cast<double>(y.size() - skip);
  double err = 0.0;
  double dev = 0.0;
  for (std::size_t t = skip; t < y.size(); ++t) {
    err += (y[t] - y_hat[t]) * (y[t] - y_hat[t]);
    dev += (y[t] - mean) * (y[t] - mean);
  }
  if (dev == 0.0) return err == 0.0 ? 100.0 : -std::numeric_limits<double>::infinity();
  return 100.0 * (1.0 - std::sqrt(err / dev));
}

void ValidationOptions::validate() const {
  if (max_lag < 1 || max_lag > 1000) {
    throw std::invalid_argument(fmt::format("validation: max_lag must be in 1..1000, got {}", max_lag));
  }
  if (!(confidence > 0.5 && confidence < 1.0)) {
    throw std::invalid_argument(fmt::format("validation: confidence must be in (0.5, 1), got {}", confidence));
  }
  if (prediction_horizon < 1) {
    throw std::invalid_argument(fmt::format("validation: prediction_horizon must be >= 1, got {}",
                                            prediction_horizon));
  }
}

namespace {
// Biased sample cross-covariance R_xy(tau) = 1/N sum_t x(t + tau) y(t), tau may be < 0.
double cross_cov(const std::vector<double>& x, const std::vector<double>& y, int tau) {
  const auto n = static_cast<long>(x.size());
  double s = 0.0;
  for (long t = std::max(0L, -static_cast<long>(tau)); t < n && t + tau < n; ++t) {
    s += x[static_cast<std::size_t>(t + tau)] * y[static_cast<std::size_t>(t)];
  }
  return s / static_cast<double>(n);
}
std::vector<double> centred(const std::vector<double>& x, std::size_t skip) {
  std::vector<double> out(x.begin() + static_cast<std::ptrdiff_t>(skip), x.end());
  double m = 0.0;
  for (double v : out) m += v;
  m /= static_cast<double>(out.size());
  for (double& v : out) v -= m;
  return out;
}
}  // namespace

ResidualTests residual_tests(const std::vector<double>& eps_all, const std::vector<double>& u_all,
                             const ValidationOptions& options, std::size_t skip) {
  options.validate();
  if (eps_all.size() != u_all.size()) {
    throw std::invalid_argument(fmt::format("residual_tests: eps has {} samples, u {}",
                                            eps_all.size(), u_all.size()));
  }
  const int M = options.max_lag;
  if (eps_all.size() < skip + static_cast<std::size_t>(4 * M)) {
    throw std::invalid_argument(fmt::format(
        "residual_tests: {} samples are too few for max_lag {} (need {})",
        eps_all.size() - std::min(skip, eps_all.size()), M, 4 * M));
  }
  const std::vector<double> e = centred(eps_all, skip);
  const std::vector<double> u = centred(u_all, skip);
  const double N = static_cast<double>(e.size());
  const double z = detail::two_sided_normal_quantile(options.confidence);
  const double alpha = 1.0 - options.confidence;
  const double re0 = cross_cov(e, e, 0);
  const double ru0 = cross_cov(u, u, 0);
  ResidualTests out;

  CorrelationTest& w = out.whiteness;
  w.bound = z / std::sqrt(N);
  for (int tau = 1; tau <= M; ++tau) {
    const double r = re0 > 0.0 ? cross_cov(e, e, tau) / re0 : 0.0;
    w.lags.push_back(tau);
    w.correlation.push_back(r);
    if (std::abs(r) > w.bound) ++w.lags_outside;
    w.statistic += N * r * r;
  }
  w.degrees_of_freedom = M;
  w.p_value = detail::chi_square_survival(w.statistic, M);
  w.passed = w.p_value > alpha;

  CorrelationTest& x = out.input_correlation;
  double p_sum = 0.0;
  for (int k = -M; k <= M; ++k) {
    const double rho_e = re0 > 0.0 ? cross_cov(e, e, k) / re0 : 0.0;
    const double rho_u = ru0 > 0.0 ? cross_cov(u, u, k) / ru0 : 0.0;
    p_sum += rho_e * rho_u;
  }
  x.bound = z * std::sqrt(std::max(p_sum, 0.0) / N);
  const double norm = std::sqrt(re0 * ru0);
  for (int tau = -M; tau <= M; ++tau) {
    const double r = norm > 0.0 ? cross_cov(e, u, tau) / norm : 0.0;
    x.lags.push_back(tau);
    x.correlation.push_back(r);
    if (std::abs(r) > x.bound) ++x.lags_outside;
  }
  // zeta = N r^T R_u^-1 r / lambda over tau = 0..M (eps(t) against u(t - tau)).
  const int m1 = M + 1;
  Eigen::VectorXd r(m1);
  Eigen::MatrixXd Ru(m1, m1);
  for (int i = 0; i < m1; ++i) {
    r(i) = cross_cov(e, u, i);
    for (int j = 0; j < m1; ++j) Ru(i, j) = cross_cov(u, u, j - i);
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(Ru);
  double zeta = 0.0;
  if (re0 > 0.0 && ldlt.info() == Eigen::Success) {
    const Eigen::VectorXd sol = ldlt.solve(r);
    zeta = N * r.dot(sol) / re0;
  }
  x.statistic = std::max(zeta, 0.0);
  x.degrees_of_freedom = m1;
  x.p_value = detail::chi_square_survival(x.statistic, m1);
  x.passed = x.p_value > alpha;
  return out;
}

ValidationReport validate(const PolynomialModel& model, const Dataset& data,
                          const ValidationOptions& options, std::size_t skip) {
  options.validate();
  ValidationReport rep;
  rep.samples = data.size() - std::min(skip, data.size());
  rep.fit_percent = fit_percent(data.y(), model.simulate(data.u()), skip);
  rep.prediction_horizon = options.prediction_horizon;
  rep.prediction_fit_percent =
      fit_percent(data.y(), model.predict(data, options.prediction_horizon), skip);
  const std::vector<double> eps = model.residuals(data);
  double s = 0.0;
  for (std::size_t t = skip; t < eps.size(); ++t) s += eps[t] * eps[t];
  rep.residual_variance = s / static_cast<double>(rep.samples);
  rep.tests = residual_tests(eps, data.u(), options, skip);
  return rep;
}

}  // namespace fesctl::ident
