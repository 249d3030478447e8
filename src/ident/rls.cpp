#include "fesctl/ident/rls.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::ident {

void RlsOptions::validate() const {
  if (parameters < 1 || parameters > 100) {
    throw std::invalid_argument(fmt::format("rls: parameters must be in 1..100, got {}", parameters));
  }
  if (!(forgetting_factor > 0.0 && forgetting_factor <= 1.0)) {
    throw std::invalid_argument(fmt::format("rls: forgetting_factor must be in (0, 1], got {}", forgetting_factor));
  }
  if (!(initial_covariance > 0.0) || !std::isfinite(initial_covariance)) {
    throw std::invalid_argument(fmt::format("rls: initial_covariance must be positive, got {}", initial_covariance));
  }
  if (!initial_theta.empty() && static_cast<int>(initial_theta.size()) != parameters) {
    throw std::invalid_argument(fmt::format("rls: initial_theta has {} values for {} parameters",
                                            initial_theta.size(), parameters));
  }
  for (double t : initial_theta) {
    if (!std::isfinite(t)) throw std::invalid_argument(fmt::format("rls: initial_theta holds {}", t));
  }
  if (!(max_covariance_trace >= 0.0) || !std::isfinite(max_covariance_trace)) {
    throw std::invalid_argument(fmt::format("rls: max_covariance_trace must be >= 0, got {}", max_covariance_trace));
  }
}

RecursiveLeastSquares::RecursiveLeastSquares(const RlsOptions& o)
    : n_(static_cast<std::size_t>(o.parameters)),
      lambda_(o.forgetting_factor),
      p0_(o.initial_covariance),
      max_trace_(o.max_covariance_trace) {
  o.validate();
  theta0_ = o.initial_theta.empty() ? std::vector<double>(n_, 0.0) : o.initial_theta;
  theta_.resize(n_);
  P_.resize(n_ * n_);
  Pphi_.resize(n_);
  K_.resize(n_);
  reset();
}

void RecursiveLeastSquares::reset() noexcept {
  for (std::size_t i = 0; i < n_; ++i) theta_[i] = theta0_[i];
  for (std::size_t i = 0; i < n_ * n_; ++i) P_[i] = 0.0;
  for (std::size_t i = 0; i < n_; ++i) P_[i * n_ + i] = p0_;
  updates_ = 0;
  skipped_ = 0;
}

double RecursiveLeastSquares::predict(std::span<const double> phi) const noexcept {
  double s = 0.0;
  const std::size_t m = phi.size() < n_ ? phi.size() : n_;
  for (std::size_t i = 0; i < m; ++i) s += phi[i] * theta_[i];
  return s;
}

double RecursiveLeastSquares::update(std::span<const double> phi, double y) noexcept {
  bool ok = phi.size() == n_ && std::isfinite(y);
  for (std::size_t i = 0; ok && i < n_; ++i) ok = std::isfinite(phi[i]);
  if (!ok) {
    ++skipped_;
    return 0.0;
  }
  const double eps = y - predict(phi);
  double denom = lambda_;
  for (std::size_t i = 0; i < n_; ++i) {
    double s = 0.0;
    for (std::size_t j = 0; j < n_; ++j) s += P_[i * n_ + j] * phi[j];
    Pphi_[i] = s;
    denom += phi[i] * s;
  }
  for (std::size_t i = 0; i < n_; ++i) {
    K_[i] = Pphi_[i] / denom;                       // (6.8)
    theta_[i] += K_[i] * eps;                       // (6.7)
  }
  // (6.9) with P symmetric: P - K (P phi)^T, then symmetrised against rounding drift.
  double trace = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::size_t j = i; j < n_; ++j) {
      const double a = (P_[i * n_ + j] - K_[i] * Pphi_[j]) / lambda_;
      const double b = (P_[j * n_ + i] - K_[j] * Pphi_[i]) / lambda_;
      const double s = 0.5 * (a + b);
      P_[i * n_ + j] = s;
      P_[j * n_ + i] = s;
    }
    trace += P_[i * n_ + i];
  }
  if (max_trace_ > 0.0 && trace > max_trace_) {
    const double scale = max_trace_ / trace;
    for (double& p : P_) p *= scale;
  }
  ++updates_;
  return eps;
}

double RecursiveLeastSquares::update(double phi, double y) noexcept {
  return update(std::span<const double>(&phi, 1), y);
}

}  // namespace fesctl::ident
