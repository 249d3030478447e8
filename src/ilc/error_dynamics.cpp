#include "fesctl/ilc/error_dynamics.hpp"

#include <stdexcept>
#include <string>

#include "fesctl/ilc/learning_matrices.hpp"

namespace fesctl::ilc {

namespace {
void check_sizes(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& L,
                 Eigen::Index n, const char* who) {
  const Eigen::Index m = P.rows();
  if (P.cols() != m || Q.rows() != m || Q.cols() != m || L.rows() != m || L.cols() != m ||
      n != m)
    throw std::invalid_argument(std::string(who) + ": P, Q, L must be " + std::to_string(m) +
                                "x" + std::to_string(m) + " and vectors of length " +
                                std::to_string(m));
}
}  // namespace

Eigen::VectorXd next_mpl_error(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q,
                               const Eigen::MatrixXd& L, int pass_length,
                               const Eigen::VectorXd& e, const Eigen::VectorXd& r,
                               const Eigen::VectorXd& v) {
  check_sizes(P, Q, L, e.size(), "next_mpl_error");
  if (r.size() != e.size() || v.size() != e.size())
    throw std::invalid_argument("next_mpl_error: r and v must have length " +
                                std::to_string(e.size()));
  const int n_bar = static_cast<int>(P.rows());
  if (pass_length < 0 || pass_length > n_bar)
    throw std::invalid_argument("next_mpl_error: pass_length must be in [0, " +
                                std::to_string(n_bar) + "], got " + std::to_string(pass_length));
  const Eigen::MatrixXd PQPinv = P * Q * model_inverse(P);
  Eigen::VectorXd masked = Eigen::VectorXd::Zero(e.size());
  masked.head(pass_length) = e.head(pass_length);
  const Eigen::VectorXd inner = e - P * (L * masked);  // (I - P L H_n) e
  const Eigen::VectorXd rv = r - v;
  const Eigen::VectorXd next = PQPinv * inner + rv - PQPinv * rv;  // (4)
  return next;
}

std::vector<LearningPass> simulate_learning(const Eigen::MatrixXd& P, const Eigen::VectorXd& v,
                                            const Eigen::VectorXd& r, const Eigen::MatrixXd& Q,
                                            const Eigen::MatrixXd& L, const Eigen::VectorXd& u1,
                                            int passes, const PassLengthRule& pass_length_rule,
                                            const LearningSimulationOptions& options) {
  check_sizes(P, Q, L, u1.size(), "simulate_learning");
  if (r.size() != u1.size() || v.size() != u1.size())
    throw std::invalid_argument("simulate_learning: r and v must have length " +
                                std::to_string(u1.size()));
  if (passes < 0)
    throw std::invalid_argument("simulate_learning: passes must be >= 0, got " +
                                std::to_string(passes));
  if (!pass_length_rule) throw std::invalid_argument("simulate_learning: no pass-length rule");
  const int n_bar = static_cast<int>(P.rows());
  std::vector<LearningPass> out;
  Eigen::VectorXd u = u1;
  for (int j = 0; j < passes; ++j) {
    LearningPass pass;
    pass.u = u;
    pass.y = P * u + v;  // (3)
    pass.pass_length = pass_length_rule(pass.y);
    if (pass.pass_length < 0 || pass.pass_length > n_bar)
      throw std::invalid_argument("simulate_learning: the pass-length rule returned " +
                                  std::to_string(pass.pass_length));
    const Eigen::VectorXd e = r - pass.y;
    pass.error_l1_mpl = e.lpNorm<1>();
    pass.error_l1_measured = e.head(pass.pass_length).lpNorm<1>();
    Eigen::VectorXd masked = Eigen::VectorXd::Zero(e.size());
    masked.head(pass.pass_length) = e.head(pass.pass_length);
    u = Q * (u + L * masked);  // (1)
    if (options.clip_input) u = u.cwiseMax(options.u_min).cwiseMin(options.u_max);
    out.push_back(std::move(pass));
  }
  return out;
}

PassLengthRule abort_below_curve(Eigen::VectorXd c) {
  return [c = std::move(c)](const Eigen::VectorXd& y) {
    if (y.size() != c.size())
      throw std::invalid_argument("abort_below_curve: y has length " + std::to_string(y.size()) +
                                  ", the curve " + std::to_string(c.size()));
    for (Eigen::Index k = 0; k < y.size(); ++k)
      if (y(k) < c(k)) return static_cast<int>(k) + 1;  // the touching sample is measured
    return static_cast<int>(y.size());
  };
}

}  // namespace fesctl::ilc
