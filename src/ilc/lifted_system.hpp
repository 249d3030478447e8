#pragma once
// Lifted (supervector) description of a SISO plant over one pass of length n_bar,
// Seel/Schauer/Raisch 2013 (at) (2)-(3):
//
//   y_j = P u_j + v,   y_j = [y(1) .. y(n_bar)]^T,   u_j = [u(1-phi) .. u(n_bar-phi)]^T
//
// The input window is shifted by the phase lead phi >= 0 (normally the relative degree
// m, the first non-zero Markov parameter). With the impulse response h_0, h_1, ... of
// the plant (h_d = 0 for d < m), y(k) = sum_t h_{k-t} u(t), so that
//
//   P(k, i) = h_{k - i + phi}      (k, i = 1..n_bar; 0 when the index is negative).
//
// For phi = m this is the lower-triangular Toeplitz matrix of (3) with p_i = h_{m+i-1};
// phi < m gives a singular P (zero diagonal), phi > m a P with entries above the
// diagonal. Inputs before the window are zero; everything independent of u_j (initial
// state, disturbance) is in v.
//
// Design code: allocates, throws std::invalid_argument naming the bad value.
#include <span>
#include <vector>

#include <Eigen/Dense>

namespace fesctl::ilc {

/// Index of the first Markov parameter with |h_d| > tol * max|h| (the relative degree
/// m). Throws when all are zero.
int relative_degree(std::span<const double> markov_h, double relative_tol = 1e-12);

/// P (n_bar x n_bar) from the impulse response h_0, h_1, ... (at least n_bar + phi
/// values, (3)). Throws for n_bar < 1, phi < 0 or too few Markov parameters.
Eigen::MatrixXd lifted_matrix(std::span<const double> markov_h, int phase_lead,
                              int pass_length);

/// Time-varying lifted matrix for a plant linearised along the reference (§2.2, the
/// non-Toeplitz case): markov_per_sample[k-1] holds the impulse response h^(k)_d of the
/// model valid at sample k, and P(k, i) = h^(k)_{k-i+phi}. n_bar = markov_per_sample.size().
Eigen::MatrixXd lifted_matrix_time_varying(
    const std::vector<std::vector<double>>& markov_per_sample, int phase_lead);

/// The masking matrix H_n of (1): diag(1 (n times), 0 (n_bar - n times)); 0 <= n <= n_bar.
Eigen::MatrixXd masking_matrix(int pass_length_max, int pass_length);

}  // namespace fesctl::ilc
