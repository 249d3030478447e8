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
  bool converged = true;
  /// Which starting point produced the result ("arx", "iv", "hannan-rissanen", ...).
  std::string start;
  /// Akaike's criterion N log(loss) + 2 p, for order comparison on the same data.
  double aic() const;
};

}  // namespace fesctl::ident
