#pragma once
// Recursive least squares with exponential forgetting (Schauer thesis (6.7)-(6.9), there for
// the scalar gain b with regressor phi = u(k-1) - u_threshold), for y(k) = phi(k)^T theta + e:
//
//   eps(k)   = y(k) - phi(k)^T theta(k-1)                       a-priori error
//   K(k)     = P(k-1) phi(k) / (lambda + phi(k)^T P(k-1) phi(k))            (6.8)
//   theta(k) = theta(k-1) + K(k) eps(k)                                     (6.7)
//   P(k)     = (I - K(k) phi(k)^T) P(k-1) / lambda                          (6.9)
//
// A streaming object: all storage is sized in the constructor; update() allocates nothing
// and throws nothing. Non-finite phi or y are not used: the sample is counted in skipped().
// With lambda < 1 and no excitation P grows like lambda^-k ("covariance wind-up"); a
// positive max_covariance_trace rescales P to that trace when exceeded.
#include <cstddef>
#include <span>
#include <vector>

namespace fesctl::ident {

struct RlsOptions {
  int parameters = 1;
  double forgetting_factor = 0.99;      ///< lambda in (0, 1]; thesis: 0.98 <= lambda < 1
  double initial_covariance = 1000.0;   ///< P(0) = p0 I
  std::vector<double> initial_theta;    ///< theta(0); empty means zeros
  double max_covariance_trace = 0.0;    ///< 0: no limit
  void validate() const;
};

class RecursiveLeastSquares {
 public:
  explicit RecursiveLeastSquares(const RlsOptions& options);

  /// One step; returns the a-priori error eps(k) (0 for a skipped sample). phi must hold
  /// parameters() values; a wrong size counts as skipped.
  double update(std::span<const double> phi, double y) noexcept;
  /// Scalar model y = theta phi (parameters() == 1), as in (6.7)-(6.9).
  double update(double phi, double y) noexcept;
  double predict(std::span<const double> phi) const noexcept;

  std::span<const double> theta() const noexcept { return theta_; }
  double theta(int i) const noexcept { return theta_[static_cast<std::size_t>(i)]; }
  /// P(i, j).
  double covariance(int i, int j) const noexcept {
    return P_[static_cast<std::size_t>(i) * n_ + static_cast<std::size_t>(j)];
  }
  int parameters() const noexcept { return static_cast<int>(n_); }
  double forgetting_factor() const noexcept { return lambda_; }
  std::size_t updates() const noexcept { return updates_; }
  std::size_t skipped() const noexcept { return skipped_; }
  /// Back to theta(0), P(0) and zero counters.
  void reset() noexcept;

 private:
  std::size_t n_;
  double lambda_;
  double p0_;
  double max_trace_;
  std::vector<double> theta0_;
  std::vector<double> theta_;
  std::vector<double> P_;    // row-major n x n
  std::vector<double> Pphi_;
  std::vector<double> K_;
  std::size_t updates_ = 0;
  std::size_t skipped_ = 0;
};

}  // namespace fesctl::ident
