#include "fesctl/ilc/learning_matrices.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::ilc {

namespace {
void check_finite(double value, const char* name) {
  if (!std::isfinite(value))
    throw std::invalid_argument(std::string(name) + " must be finite, got " +
                                std::to_string(value));
}
}  // namespace

Eigen::MatrixXd diagonal_learning_matrix(int pass_length, double lambda) {
  if (pass_length < 1)
    throw std::invalid_argument("diagonal_learning_matrix: pass_length must be >= 1, got " +
                                std::to_string(pass_length));
  check_finite(lambda, "lambda");
  return lambda * Eigen::MatrixXd::Identity(pass_length, pass_length);
}

Eigen::MatrixXd inversion_learning_matrix(int pass_length, double l1, double l2) {
  if (pass_length < 2)
    throw std::invalid_argument("inversion_learning_matrix: pass_length must be >= 2, got " +
                                std::to_string(pass_length));
  check_finite(l1, "l1");
  check_finite(l2, "l2");
  const int n = pass_length;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    L(i, i) = l1;
    for (int d = 1; d <= i; ++d)
      L(i, i - d) = l2 * static_cast<double>(n - d) / static_cast<double>(n - 1);
  }
  return L;
}

Eigen::MatrixXd model_inverse(const Eigen::MatrixXd& P) {
  if (P.rows() != P.cols() || P.rows() == 0)
    throw std::invalid_argument("model_inverse: P must be square and non-empty, got " +
                                std::to_string(P.rows()) + "x" + std::to_string(P.cols()));
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(P);
  const double rcond = lu.rcond();
  if (!lu.isInvertible() || !(rcond > 1e-12))
    throw std::invalid_argument("model_inverse: P is singular (rcond " + std::to_string(rcond) +
                                "); is the phase lead below the relative degree?");
  return lu.inverse();
}

}  // namespace fesctl::ilc
