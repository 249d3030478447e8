#pragma once
// What every estimator returns: the model, the parameter covariance and its standard
// deviations laid out like the polynomials, and a summary of the optimisation.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fesctl/ident/polynomial_model.hpp"

namespace fesctl::ident {

/// Standard deviation of each coefficient, same layout as the model polynomials; 0 for
/// coefficients that are fixed (the leading 1 of A, C, D, F, a known D, leading delay).
struct CoefficientStd {
  std::vector<double> A, B, C, D, F;
};

/// How an estimator stopped. Only `converged` (an iterative minimum) and `closed_form` (least
/// squares, instrumental variables: no iteration) are results to build on.
enum class Termination {
  closed_form,      ///< a linear estimate, no iteration
  converged,        ///< Gauss-Newton promises (or an accepted step achieves) a relative
                    ///< decrease of the loss below the tolerance at an interior point
  stalled,          ///< no step decreases the loss although the local model says one should
  at_bound,         ///< a root of F (or of an estimated C, D) is held at the stability bound:
                    ///< the unconstrained minimum lies outside the model set
  iteration_limit,  ///< max_iterations used up while the loss was still decreasing
  unidentifiable,   ///< every coefficient of B lies within two standard deviations of 0:
                    ///< the data, as the criterion weights them, do not determine the plant
};
std::string to_string(Termination t);

struct Estimate {
  PolynomialModel model;
  CoefficientStd std_dev;
  /// Free parameters theta = [a_1..a_na, b_0..b_nb, c_1..c_nc, d_1..d_nd, f_1..f_nf]
  /// (d omitted when D is fixed) and their covariance lambda (J^T J)^-1 with J the
  /// Jacobian of the prediction errors (Ljung (9.17)); names like "a1", "b0".
  Eigen::VectorXd theta;
  Eigen::MatrixXd covariance;
  std::vector<std::string> parameter_names;
  /// Mean squared one-step prediction error over the samples used, and how many.
  double loss = 0.0;
  std::size_t samples_used = 0;
  /// Simulation fit on the estimation data, percent (see validation.hpp).
  double fit_percent = 0.0;
  int iterations = 0;
  /// True exactly when termination is converged or closed_form; a caller that must refuse a
  /// failed fit tests this and names `termination_detail`.
  bool converged = true;
  Termination termination = Termination::closed_form;
  /// One sentence on why it stopped (the root at the bound, the last step size, ...).
  std::string termination_detail;
  /// Which starting point produced the result ("arx", "iv", "hannan-rissanen", ...).
  std::string start;
  /// Akaike's criterion N log(loss) + 2 p, for order comparison on the same data.
  double aic() const;
};

}  // namespace fesctl::ident
