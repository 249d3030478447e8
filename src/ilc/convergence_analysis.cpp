#include "fesctl/ilc/convergence_analysis.hpp"

#include <stdexcept>
#include <string>

#include "fesctl/ilc/learning_matrices.hpp"
#include "fesctl/ilc/lifted_model.hpp"
#include "fesctl/ilc/q_filter.hpp"

namespace fesctl::ilc {

ConvergenceAnalysis analyze_convergence(const model::TransferFunction& G,
                                        const ConvergenceAnalysisOptions& options) {
  if (options.l1.has_value() != options.l2.has_value())
    throw std::invalid_argument("l1 and l2 must be given together");
  ConvergenceAnalysis a;
  a.pass_length = options.pass_length;
  a.relative_degree = relative_degree(G);
  a.phase_lead = options.phase_lead.value_or(a.relative_degree);
  const Eigen::MatrixXd P = lifted_matrix(G, options.pass_length, a.phase_lead);
  // A phase lead past the plant's response leaves nothing to learn from: P = 0 and every
  // lambda gives gamma = 1, which would rank lambda = 0 as "fastest".
  if (P.isZero(0.0)) {
    throw std::invalid_argument("--phase-lead-samples = " + std::to_string(a.phase_lead) +
                                ": the lifted plant over "
                                "--pass-length-samples = " +
                                std::to_string(options.pass_length) +
                                " is zero (the lead is past the plant's response; the relative degree is " +
                                std::to_string(a.relative_degree) + "), so no learning gain can be judged");
  }
  a.sweep = sweep_diagonal_gain(P, lambda_grid(options.lambda_min, options.lambda_max, options.lambda_step));
  a.diagonal = design_diagonal_gain(P);
  if (options.l1) {
    const Eigen::MatrixXd L = inversion_learning_matrix(options.pass_length, *options.l1, *options.l2);
    a.l1 = options.l1;
    a.l2 = options.l2;
    a.gamma_inv = convergence_gamma(P, L);
    a.gamma_inv_2norm = convergence_gamma_2norm(P, L);
  }
  if (!options.reference.empty() || !options.toe_contact.empty()) {
    const auto n = static_cast<std::size_t>(options.pass_length);
    if (options.reference.size() != n || options.toe_contact.size() != n) {
      throw std::invalid_argument("the reference has " + std::to_string(options.reference.size()) +
                                  " samples and the toe-contact curve " +
                                  std::to_string(options.toe_contact.size()) +
                                  ": both need --pass-length-samples = " + std::to_string(n));
    }
    for (const std::vector<double>& y : options.passes) {
      if (y.size() > n) {
        throw std::invalid_argument("a recorded pass has " + std::to_string(y.size()) +
                                    " samples, more than n_bar = " + std::to_string(n));
      }
    }
    const Eigen::MatrixXd Q = options.q_filter ? zero_phase_q_filter(options.pass_length, *options.q_filter)
                                               : identity_q_filter(options.pass_length);
    a.condition_lambda = options.condition_lambda;
    a.full_pass =
        full_pass_condition(P, diagonal_learning_matrix(options.pass_length, options.condition_lambda), Q,
                            options.reference, options.toe_contact, options.passes);
  }
  return a;
}

nlohmann::json ConvergenceAnalysis::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  out["pass_length"] = pass_length;
  out["phase_lead"] = phase_lead;
  out["relative_degree"] = relative_degree;
  out["lambda"] = sweep.lambda;
  out["gamma"] = sweep.gamma;
  out["gamma_2norm"] = sweep.gamma_2norm;
  out["monotone_lambda_max"] = diagonal.monotone_lambda_max;
  out["best_lambda"] = diagonal.best_lambda;
  out["best_gamma"] = diagonal.best_gamma;
  if (gamma_inv) {
    out["l1"] = *l1;
    out["l2"] = *l2;
    out["gamma_inv"] = *gamma_inv;
    out["gamma_inv_2norm"] = *gamma_inv_2norm;
  }
  if (full_pass) {
    nlohmann::json f = full_pass->to_json();
    f["lambda"] = *condition_lambda;
    out["full_pass_condition"] = f;
  }
  return out;
}

}  // namespace fesctl::ilc
