#pragma once
// Error dynamics of the variable-pass-length law, Seel/Schauer/Raisch 2013 (4):
//
//   e_{j+1} = P Q P^-1 (I - P L H_{n_j}) e_j + (I - P Q P^-1)(r - v)
//
// for the lifted plant y = P u + v (3) and the law u_{j+1} = Q (u_j + L H_{n_j} e_j) (1).
// simulate_learning() iterates the law itself in the input domain (no P^-1 needed, and
// optionally with the input clipped to [u_min, u_max]), so the two can check each other.
#include <functional>
#include <vector>

#include <Eigen/Dense>

namespace fesctl::ilc {

/// One step of (4). Throws on size mismatch, n_j outside [0, n_bar] or singular P.
Eigen::VectorXd next_mpl_error(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q,
                               const Eigen::MatrixXd& L, int pass_length,
                               const Eigen::VectorXd& e, const Eigen::VectorXd& r,
                               const Eigen::VectorXd& v);

/// Pass length of a pass from its full (MPL) output y: e.g. the first sample below the
/// toe-contact curve. Must return a value in [0, n_bar].
using PassLengthRule = std::function<int(const Eigen::VectorXd& y_full)>;

struct LearningPass {
  Eigen::VectorXd u;       ///< input profile applied in this pass
  Eigen::VectorXd y;       ///< full (MPL) output P u + v
  int pass_length = 0;     ///< n_j
  double error_l1_mpl = 0.0;       ///< ||e_j||_1
  double error_l1_measured = 0.0;  ///< ||H_{n_j} e_j||_1
};

struct LearningSimulationOptions {
  bool clip_input = false;
  double u_min = 0.0;
  double u_max = 1.0;
};

/// Runs `passes` passes of (1) on y = P u + v from u_1.
std::vector<LearningPass> simulate_learning(const Eigen::MatrixXd& P, const Eigen::VectorXd& v,
                                            const Eigen::VectorXd& r, const Eigen::MatrixXd& Q,
                                            const Eigen::MatrixXd& L, const Eigen::VectorXd& u1,
                                            int passes, const PassLengthRule& pass_length_rule,
                                            const LearningSimulationOptions& options = {});

/// Rule: the pass ends at the first sample k (1-based) with y(k) < c(k), which is still
/// measured, so n_j = k; n_j = n_bar when there is none. This is the toe-contact abort of §2.2/§3.
PassLengthRule abort_below_curve(Eigen::VectorXd c);

}  // namespace fesctl::ilc
