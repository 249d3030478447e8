#pragma once
// Convergence analysis of the variable-pass-length law (1), Seel/Schauer/Raisch 2013 §2.2.
//
// Theorem 1: for y = P u + v, Q = I and any pass-length sequence {n_j}, the 1-norm of
// the maximum-pass-length (MPL) error e_j = r - P u_j - v is monotonically decreasing
// iff
//            gamma := || I - P L ||_1 <= 1                                       (5)
// (induced 1-norm = largest absolute column sum), and then
//            || H_{n_j} e_{j+1} ||_1 <= gamma || H_{n_j} e_j ||_1                (6)
// so L is designed by minimising gamma (Bild 6). The classical condition
// ||I - P L||_2 <= 1 (largest singular value) is given for comparison: it does not
// guarantee monotonicity under variable pass length.
#include <vector>

#include <Eigen/Dense>

namespace fesctl::ilc {

/// max_l sum_i |M(i, l)|.
double induced_one_norm(const Eigen::MatrixXd& M);
/// gamma of (5).
double convergence_gamma(const Eigen::MatrixXd& P, const Eigen::MatrixXd& L);
/// ||I - P L||_2.
double convergence_gamma_2norm(const Eigen::MatrixXd& P, const Eigen::MatrixXd& L);

/// gamma(lambda) of L_diag(lambda) over a grid.
struct LambdaSweep {
  std::vector<double> lambda;
  std::vector<double> gamma;        ///< 1-norm, (5)
  std::vector<double> gamma_2norm;  ///< 2-norm counterpart
};
LambdaSweep sweep_diagonal_gain(const Eigen::MatrixXd& P, const std::vector<double>& lambdas);
/// lambda_min, lambda_min + step, ... <= lambda_max (+ half a step of rounding slack).
std::vector<double> lambda_grid(double lambda_min, double lambda_max, double step);

/// Design of L_diag: gamma(lambda) = ||I - lambda P||_1 is convex in lambda with
/// gamma(0) = 1, so {lambda >= 0 : gamma <= 1} = [0, monotone_lambda_max]. The minimum is
/// found by golden-section search and the upper end by bisection (to 1e-9).
struct DiagonalGainDesign {
  double best_lambda = 0.0;
  double best_gamma = 1.0;
  double monotone_lambda_max = 0.0;  ///< 0 when no lambda > 0 gives gamma <= 1
};
/// Searches lambda in [0, lambda_search_max] (lambda_search_max is doubled while gamma
/// stays <= 1 there). Throws for a non-square P or lambda_search_max <= 0.
DiagonalGainDesign design_diagonal_gain(const Eigen::MatrixXd& P, double lambda_search_max = 4.0);

/// Design of L_inv(l1, l2) by grid search of gamma over l1 x l2.
struct InversionGainDesign {
  double l1 = 0.0;
  double l2 = 0.0;
  double gamma = 1.0;
  Eigen::MatrixXd gamma_grid;  ///< gamma_grid(a, b) for l1_values[a], l2_values[b]
};
InversionGainDesign design_inversion_gain(const Eigen::MatrixXd& P,
                                          const std::vector<double>& l1_values,
                                          const std::vector<double>& l2_values);

}  // namespace fesctl::ilc
