#pragma once
// The convergence analysis of `fesctl ilc analyze` as one typed result (Seel/Schauer/Raisch
// 2013, Theorem 1 (5), Bild 6): gamma(lambda) of L_diag over a grid, the monotone range and
// the fastest lambda, and optionally gamma of L_inv(l1, l2). The command line and the Python
// package (fesctl.ilc.analyze) both serialise it with to_json(), so they carry the same keys.
#include <nlohmann/json.hpp>
#include <optional>

#include <vector>

#include "fesctl/ilc/convergence.hpp"
#include "fesctl/ilc/full_pass_condition.hpp"
#include "fesctl/ilc/q_filter.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace fesctl::ilc {

struct ConvergenceAnalysisOptions {
  int pass_length = 40;           ///< n_bar in samples
  std::optional<int> phase_lead;  ///< phi in samples; default the relative degree
  double lambda_min = 0.0;
  double lambda_max = 2.0;
  double lambda_step = 0.05;
  std::optional<double> l1, l2;  ///< L_inv(l1, l2); both or neither
  /// The full-pass condition (§2.2, footnote 3) is evaluated when a reference is given:
  /// r(1..n_bar) and c(1..n_bar), optionally measured passes y_j(1..n_j), for
  /// L_diag(condition_lambda) and the Q below (none: Q = I).
  std::vector<double> reference, toe_contact;
  std::vector<std::vector<double>> passes;
  double condition_lambda = 0.6;
  std::optional<QFilterOptions> q_filter;
};

struct ConvergenceAnalysis {
  int pass_length = 0;
  int phase_lead = 0;
  int relative_degree = 0;
  LambdaSweep sweep;  ///< gamma (5) and its 2-norm counterpart over the grid
  DiagonalGainDesign diagonal;
  std::optional<double> l1, l2;
  std::optional<double> gamma_inv, gamma_inv_2norm;  ///< of L_inv(l1, l2)
  std::optional<double> condition_lambda;
  std::optional<FullPassCondition> full_pass;  ///< with a reference
  /// "pass_length", "phase_lead", "relative_degree", "lambda", "gamma", "gamma_2norm",
  /// "monotone_lambda_max", "best_lambda", "best_gamma" and, with L_inv, "l1", "l2",
  /// "gamma_inv", "gamma_inv_2norm"; with a reference "full_pass_condition" (its
  /// to_json() plus "lambda").
  nlohmann::json to_json() const;
};

/// Throws std::invalid_argument when only one of l1, l2 is given, an option is out of range
/// or the reference / toe-contact curve do not have pass_length samples.
ConvergenceAnalysis analyze_convergence(const model::TransferFunction& G,
                                        const ConvergenceAnalysisOptions& options);

}  // namespace fesctl::ilc
