#pragma once
// Prediction-error estimation of ARMAX, output-error and Box-Jenkins models (thesis §5.7.1,
// §6.3.1; Schauer et al. 2002 (1)-(2)). For the model of polynomial_model.hpp the one-step
// prediction error is
//
//   eps(k, theta) = D/C (A y(k) - q^-nk B/F u(k))
//
// and theta minimises V = 1/N sum eps^2 over k >= n0 (n0 = na+nb+nc+nd+nf+nk, the filters'
// start-up). B/F u starts from rest (detrended data: the plant at its operating point);
// the FIR part D (A y - w) is used only from k = na + nd on, where it sees real samples,
// so that a nonzero output at the record's start (drift, ripple) leaves no transient. Its Jacobian J = d eps/d theta is obtained by
// filtering (Ljung §10.3):
//   d eps/d a_i = D/C y(k-i)          d eps/d b_i = -D/(C F) u(k-nk-i)
//   d eps/d c_i = -1/C eps(k-i)        d eps/d d_i =  1/C v(k-i),   v = A y - B/F u
//   d eps/d f_i = D/(C F) w(k-i),      w = q^-nk B/F u
// The optimiser is Levenberg-Marquardt, (J^T J + mu diag J^T J) delta = -J^T eps, with
// stability projection: after every step the roots of C and D are reflected into
// |z| <= stability_radius (this keeps the noise spectrum), and a step that makes F
// unstable is rejected (A is left free: the ARMAX predictor D/C (A y - B u) is stable for
// any A). Several starting points are tried and the lowest loss is
// kept: ARX/IV estimates and a Hannan-Rissanen (long ARX, then linear regression on the
// estimated innovations) estimate of the noise polynomials.
//
// The parameter covariance is lambda (J^T J)^-1 with lambda = N V / (N - p).
//
// A known disturbance polynomial D (Schauer et al. 2002 (2): D = (1 - q^-1)(1 - 2 cos(f_d Ts)
// q^-1 + q^-2)) may be fixed: it then filters the data but is not estimated. Roots of a
// fixed D on the unit circle are allowed; C stays stable.
#include <optional>

#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/estimate.hpp"
#include "fesctl/ident/polynomial_model.hpp"

namespace fesctl::ident {

struct PemOptions {
  int max_iterations = 100;
  /// Stop when the relative decrease of V in an accepted step is below this.
  double relative_tolerance = 1e-9;
  /// Roots of C, D (when estimated) and F are kept inside |z| <= stability_radius.
  double stability_radius = 0.999;
  /// Try every starting point (else only the first, cheapest one).
  bool multiple_starts = true;
  /// Known D (monic): structures armax and bj only; then nd must be 0 or deg D.
  std::optional<Polynomial> fixed_D;
  void validate() const;
};

/// Dispatch on the structure (arx uses least squares unless D is fixed).
Estimate estimate(const Dataset& data, ModelStructure structure, const ModelOrders& orders,
                  const PemOptions& options = {});
Estimate armax(const Dataset& data, const ModelOrders& orders, const PemOptions& options = {});
Estimate oe(const Dataset& data, const ModelOrders& orders, const PemOptions& options = {});
Estimate bj(const Dataset& data, const ModelOrders& orders, const PemOptions& options = {});

/// Levenberg-Marquardt from a given model (its structure and polynomial degrees define the
/// parameterisation; its D is kept fixed when options.fixed_D is set).
Estimate refine(const Dataset& data, const PolynomialModel& start, const PemOptions& options = {});

/// Samples at the start that the loss leaves out (n0 above).
std::size_t startup_samples(const ModelOrders& orders);

}  // namespace fesctl::ident
