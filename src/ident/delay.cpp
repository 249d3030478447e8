#include "fesctl/ident/delay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "fesctl/ident/filtering.hpp"
#include "fesctl/ident/preprocess.hpp"
#include "fesctl/ident/statistics.hpp"

namespace fesctl::ident {

void DelayOptions::validate() const {
  if (max_delay < 0 || max_delay > 1000) {
    throw std::invalid_argument(fmt::format("delay: max_delay must be in 0..1000, got {}", max_delay));
  }
  if (prewhitening_order < 0 || prewhitening_order > 100) {
    throw std::invalid_argument(
        fmt::format("delay: prewhitening_order must be in 0..100, got {}", prewhitening_order));
  }
  if (!(confidence > 0.5 && confidence < 1.0)) {
    throw std::invalid_argument(fmt::format("delay: confidence must be in (0.5, 1), got {}", confidence));
  }
  if (!(relative_threshold >= 0.0 && relative_threshold < 1.0)) {
    throw std::invalid_argument(
        fmt::format("delay: relative_threshold must be in [0, 1), got {}", relative_threshold));
  }
}

DelayEstimate estimate_delay(const Dataset& data, const DelayOptions& options) {
  options.validate();
  const std::size_t n = data.size();
  const int p = options.prewhitening_order;
  const auto need = static_cast<std::size_t>(10 * (p + options.max_delay) + 20);
  if (n < need) {
    throw std::invalid_argument(fmt::format(
        "delay: {} samples are too few for max_delay {} and prewhitening order {} (need {})", n,
        options.max_delay, p, need));
  }
  const std::vector<double> u = remove_trend(data.u(), fit_trend(data.u(), Detrend::mean));
  const std::vector<double> y = remove_trend(data.y(), fit_trend(data.y(), Detrend::mean));
  // L(q^-1) = 1 + l_1 q^-1 + ... + l_p q^-p from the least-squares AR fit of u.
  std::vector<double> L(static_cast<std::size_t>(p) + 1, 0.0);
  L[0] = 1.0;
  if (p > 0) {
    const auto rows = static_cast<Eigen::Index>(n - static_cast<std::size_t>(p));
    Eigen::MatrixXd phi(rows, p);
    Eigen::VectorXd Y(rows);
    for (std::size_t t = static_cast<std::size_t>(p); t < n; ++t) {
      const auto r = static_cast<Eigen::Index>(t - static_cast<std::size_t>(p));
      Y(r) = u[t];
      for (int i = 1; i <= p; ++i) phi(r, i - 1) = -u[t - static_cast<std::size_t>(i)];
    }
    const Eigen::VectorXd l = phi.colPivHouseholderQr().solve(Y);
    for (int i = 1; i <= p; ++i) L[static_cast<std::size_t>(i)] = l(i - 1);
  }
  const std::vector<double> eu = detail::filter(L, {1.0}, u);
  const std::vector<double> ey = detail::filter(L, {1.0}, y);
  const auto t0 = static_cast<std::size_t>(p);
  double su = 0.0;
  double sy = 0.0;
  for (std::size_t t = t0; t < n; ++t) {
    su += eu[t] * eu[t];
    sy += ey[t] * ey[t];
  }
  if (su <= 0.0 || sy <= 0.0) {
    throw std::invalid_argument(fmt::format("delay: input '{}' or output '{}' is constant",
                                            data.input().name, data.output().name));
  }
  DelayEstimate est;
  const double norm = std::sqrt(su * sy);
  for (int k = 0; k <= options.max_delay; ++k) {
    double s = 0.0;
    for (std::size_t t = t0; t + static_cast<std::size_t>(k) < n; ++t) s += eu[t] * ey[t + static_cast<std::size_t>(k)];
    est.correlation.push_back(s / norm);
  }
  est.bound = detail::two_sided_normal_quantile(options.confidence) / std::sqrt(static_cast<double>(n - t0));
  double peak = 0.0;
  for (double r : est.correlation) peak = std::max(peak, std::abs(r));
  const double threshold = std::max(est.bound, options.relative_threshold * peak);
  for (int k = 0; k <= options.max_delay; ++k) {
    if (std::abs(est.correlation[static_cast<std::size_t>(k)]) > threshold) {
      est.nk = k;
      return est;
    }
  }
  throw std::invalid_argument(fmt::format(
      "delay: no lag 0..{} has a significant input-output correlation (largest |r| = {:.4g}, "
      "bound {:.4g}); is input '{}' exciting output '{}'?",
      options.max_delay, peak, est.bound, data.input().name, data.output().name));
}

}  // namespace fesctl::ident
