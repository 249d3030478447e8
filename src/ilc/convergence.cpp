#include "fesctl/ilc/convergence.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fesctl/ilc/learning_matrices.hpp"

namespace fesctl::ilc {

namespace {
void check_square(const Eigen::MatrixXd& P, const char* who) {
  if (P.rows() != P.cols() || P.rows() == 0)
    throw std::invalid_argument(std::string(who) + ": P must be square and non-empty, got " +
                                std::to_string(P.rows()) + "x" + std::to_string(P.cols()));
}
void check_same(const Eigen::MatrixXd& P, const Eigen::MatrixXd& L, const char* who) {
  check_square(P, who);
  if (L.rows() != P.rows() || L.cols() != P.cols())
    throw std::invalid_argument(std::string(who) + ": L is " + std::to_string(L.rows()) + "x" +
                                std::to_string(L.cols()) + ", P is " + std::to_string(P.rows()) +
                                "x" + std::to_string(P.cols()));
}
Eigen::MatrixXd error_map(const Eigen::MatrixXd& P, const Eigen::MatrixXd& L) {
  Eigen::MatrixXd M = -P * L;
  M.diagonal().array() += 1.0;
  return M;
}
}  // namespace

double induced_one_norm(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 0.0;
  return M.cwiseAbs().colwise().sum().maxCoeff();
}

double convergence_gamma(const Eigen::MatrixXd& P, const Eigen::MatrixXd& L) {
  check_same(P, L, "convergence_gamma");
  return induced_one_norm(error_map(P, L));
}

double convergence_gamma_2norm(const Eigen::MatrixXd& P, const Eigen::MatrixXd& L) {
  check_same(P, L, "convergence_gamma_2norm");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(error_map(P, L));
  return svd.singularValues()(0);
}

std::vector<double> lambda_grid(double lambda_min, double lambda_max, double step) {
  if (!std::isfinite(lambda_min) || !std::isfinite(lambda_max) || lambda_max < lambda_min)
    throw std::invalid_argument("lambda_grid: need lambda_min <= lambda_max, got " +
                                std::to_string(lambda_min) + " and " + std::to_string(lambda_max));
  if (!(step > 0.0))
    throw std::invalid_argument("lambda_grid: step must be > 0, got " + std::to_string(step));
  const double count = std::floor((lambda_max - lambda_min) / step + 0.5);
  if (count > 1e6) throw std::invalid_argument("lambda_grid: more than 1e6 points");
  std::vector<double> grid;
  for (int i = 0; i <= static_cast<int>(count); ++i) grid.push_back(lambda_min + i * step);
  return grid;
}

LambdaSweep sweep_diagonal_gain(const Eigen::MatrixXd& P, const std::vector<double>& lambdas) {
  check_square(P, "sweep_diagonal_gain");
  const int n = static_cast<int>(P.rows());
  LambdaSweep sweep;
  for (double lambda : lambdas) {
    const Eigen::MatrixXd L = diagonal_learning_matrix(n, lambda);
    sweep.lambda.push_back(lambda);
    sweep.gamma.push_back(convergence_gamma(P, L));
    sweep.gamma_2norm.push_back(convergence_gamma_2norm(P, L));
  }
  return sweep;
}

DiagonalGainDesign design_diagonal_gain(const Eigen::MatrixXd& P, double lambda_search_max) {
  check_square(P, "design_diagonal_gain");
  if (!(lambda_search_max > 0.0) || !std::isfinite(lambda_search_max))
    throw std::invalid_argument("design_diagonal_gain: lambda_search_max must be > 0, got " +
                                std::to_string(lambda_search_max));
  const auto gamma = [&](double lambda) {
    Eigen::MatrixXd M = -lambda * P;
    M.diagonal().array() += 1.0;
    return induced_one_norm(M);
  };
  double upper = lambda_search_max;
  while (gamma(upper) <= 1.0 && upper < 1e6) upper *= 2.0;
  // Golden-section search of the convex gamma on [0, upper].
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = 0.0, b = upper;
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double gc = gamma(c), gd = gamma(d);
  while (b - a > 1e-10 * (1.0 + upper)) {
    if (gc <= gd) {
      b = d; d = c; gd = gc;
      c = b - ratio * (b - a); gc = gamma(c);
    } else {
      a = c; c = d; gc = gd;
      d = a + ratio * (b - a); gd = gamma(d);
    }
  }
  DiagonalGainDesign design;
  design.best_lambda = 0.5 * (a + b);
  design.best_gamma = gamma(design.best_lambda);
  if (design.best_gamma >= 1.0) {
    design.best_lambda = 0.0;
    design.best_gamma = 1.0;
    design.monotone_lambda_max = 0.0;
    return design;
  }
  // Bisection for gamma(lambda) = 1 on [best_lambda, upper] (gamma(upper) > 1).
  double lo = design.best_lambda, hi = upper;
  while (hi - lo > 1e-10) {
    const double mid = 0.5 * (lo + hi);
    (gamma(mid) <= 1.0 ? lo : hi) = mid;
  }
  design.monotone_lambda_max = lo;
  return design;
}

InversionGainDesign design_inversion_gain(const Eigen::MatrixXd& P,
                                          const std::vector<double>& l1_values,
                                          const std::vector<double>& l2_values) {
  check_square(P, "design_inversion_gain");
  if (l1_values.empty() || l2_values.empty())
    throw std::invalid_argument("design_inversion_gain: empty l1 or l2 grid");
  const int n = static_cast<int>(P.rows());
  InversionGainDesign design;
  design.gamma = std::numeric_limits<double>::infinity();
  design.gamma_grid.resize(static_cast<Eigen::Index>(l1_values.size()),
                           static_cast<Eigen::Index>(l2_values.size()));
  for (std::size_t a = 0; a < l1_values.size(); ++a)
    for (std::size_t b = 0; b < l2_values.size(); ++b) {
      const double g =
          convergence_gamma(P, inversion_learning_matrix(n, l1_values[a], l2_values[b]));
      design.gamma_grid(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = g;
      if (g < design.gamma) {
        design.gamma = g;
        design.l1 = l1_values[a];
        design.l2 = l2_values[b];
      }
    }
  return design;
}

}  // namespace fesctl::ilc
