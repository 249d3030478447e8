#pragma once
// Model validation on data the model was not estimated from (Schauer et al. 2002 Bild 9
// compares multi-step predictions of deg F = 1, 2, 3; Schauer et al. 2000 split the record
// into estimation and validation parts).
//
//   fit = 100 (1 - |y - y^| / |y - mean(y)|)  percent (MATLAB's compare() NRMSE fit)
//
// Residual tests (Ljung, System Identification, §16.6), with eps the one-step prediction
// errors and N samples:
//   whiteness:  r(tau) = R_eps(tau)/R_eps(0), tau = 1..M, each inside +-z/sqrt(N) for white
//               eps; portmanteau Q = N sum r(tau)^2 ~ chi^2(M).
//   input:      r_eu(tau) = R_eps,u(tau)/sqrt(R_eps(0) R_u(0)), tau = -M..M, bound
//               z sqrt(sum_k rho_eps(k) rho_u(k) / N); statistic on tau = 0..M:
//               zeta = N r^T R_u^-1 r / lambda ~ chi^2(M+1), with r(tau) = (1/N) sum eps(t) u(t-tau).
// A test passes when its p-value exceeds 1 - confidence.
#include <cstddef>
#include <vector>

#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/polynomial_model.hpp"

namespace fesctl::ident {

/// NRMSE fit in percent over samples [skip, N); 100 is perfect, may be negative.
double fit_percent(const std::vector<double>& y, const std::vector<double>& y_hat,
                   std::size_t skip = 0);

struct ValidationOptions {
  int max_lag = 25;          ///< M
  double confidence = 0.99;  ///< of the bounds and tests
  int prediction_horizon = 10;  ///< k of the k-step prediction fit (samples, >= 1)
  void validate() const;
};

struct CorrelationTest {
  std::vector<int> lags;
  std::vector<double> correlation;  ///< normalised, one per lag
  double bound = 0.0;               ///< +- confidence bound for each lag
  int lags_outside = 0;
  double statistic = 0.0;
  int degrees_of_freedom = 0;
  double p_value = 1.0;
  bool passed = true;
};

struct ResidualTests {
  CorrelationTest whiteness;
  CorrelationTest input_correlation;
};

/// Tests on residuals eps and input u (same length), ignoring the first skip samples.
ResidualTests residual_tests(const std::vector<double>& eps, const std::vector<double>& u,
                             const ValidationOptions& options = {}, std::size_t skip = 0);

struct ValidationReport {
  double fit_percent = 0.0;             ///< simulation (infinite horizon)
  double prediction_fit_percent = 0.0;  ///< k-step prediction, k = prediction_horizon
  int prediction_horizon = 0;
  double residual_variance = 0.0;       ///< mean eps^2
  ResidualTests tests;
  std::size_t samples = 0;
};

/// Fits and residual tests of model on data; the first skip samples (initial transient
/// of the filters) are left out of every number.
ValidationReport validate(const PolynomialModel& model, const Dataset& data,
                          const ValidationOptions& options = {}, std::size_t skip = 0);

}  // namespace fesctl::ident
