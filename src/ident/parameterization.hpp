#pragma once
// Internal: the map between a model's free coefficients and the parameter vector
//   theta = [a_1..a_na, b_0..b_nb, c_1..c_nc, d_1..d_nd, f_1..f_nf]
// (d left out when D is known), shared by the least-squares and prediction-error code.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fesctl/ident/estimate.hpp"
#include "fesctl/ident/polynomial_model.hpp"

namespace fesctl::ident::detail {

struct Parameterization {
  ModelStructure structure = ModelStructure::arx;
  ModelOrders orders;
  /// Known disturbance polynomial (empty: D is estimated with nd coefficients).
  std::vector<double> fixed_D;

  int size() const;
  int nd_free() const { return fixed_D.empty() ? orders.nd : 0; }
  PolynomialModel to_model(const Eigen::VectorXd& theta, double Ts_s) const;
  Eigen::VectorXd from_model(const PolynomialModel& m) const;
  std::vector<std::string> names() const;
  CoefficientStd std_dev(const Eigen::MatrixXd& covariance) const;
};

}  // namespace fesctl::ident::detail
