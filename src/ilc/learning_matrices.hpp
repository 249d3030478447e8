#pragma once
// Learning matrices L for the law u_{j+1} = Q (u_j + L H_{n_j} e_j) (1),
// Seel/Schauer/Raisch 2013 §4. All are n_bar x n_bar.
//
//   L_diag(lambda)  = lambda I
//   L_inv(l1, l2)   lower-triangular Toeplitz with
//                     L(i, i)     = l1
//                     L(i, i - d) = l2 (n_bar - d) / (n_bar - 1),   d = 1 .. n_bar-1
//                   (the printed matrix: l2 on the first subdiagonal, (n-2) l2/(n-1) on
//                   the second, ..., l2/(n-1) in the corner), a two-parameter fit of the
//                   structure of P^-1; the seed reports L_inv(0.9, -0.01) ~ P^-1 for (7).
//   P^-1            the model inverse: with L = P^-1 the error on the first n_j samples
//                   vanishes in one pass ((6) with gamma = 0).
#include <Eigen/Dense>

namespace fesctl::ilc {

Eigen::MatrixXd diagonal_learning_matrix(int pass_length, double lambda);
/// Throws for pass_length < 2 (the corner formula divides by n_bar - 1).
Eigen::MatrixXd inversion_learning_matrix(int pass_length, double l1, double l2);
/// P^-1; throws std::invalid_argument when P is not square or numerically singular
/// (reciprocal condition number below 1e-12).
Eigen::MatrixXd model_inverse(const Eigen::MatrixXd& P);

}  // namespace fesctl::ilc
