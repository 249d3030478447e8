#pragma once
// The lifted matrix P (Seel/Schauer/Raisch 2013 (3)) of a transfer function
// G = q^-nk B/A, from its Markov parameters (TransferFunction::impulse_response).
#include <optional>

#include <Eigen/Dense>

#include "fesctl/model/transfer_function.hpp"

namespace fesctl::ilc {

/// Relative degree m of G: the index of its first non-zero Markov parameter (nk plus
/// leading zeros of B).
int relative_degree(const model::TransferFunction& G);

/// P (pass_length x pass_length) with phase lead phi (default: the relative degree).
Eigen::MatrixXd lifted_matrix(const model::TransferFunction& G, int pass_length,
                              std::optional<int> phase_lead = std::nullopt);

}  // namespace fesctl::ilc
