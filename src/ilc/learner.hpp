#pragma once
// Run-time variable-pass-length learner: the law (1) of Seel/Schauer/Raisch 2013,
//
//   u_{j+1} = sat_[u_min, u_max]( Q (u_j + L H_{n_j} w(e_j)) ),   e_j = r - y_j,
//
// given only the first n_j measured samples of the last pass. w is the identity for the
// linear law; the asymmetric variant of §6 scales negative errors (angle above the
// reference) by high_angle_weight in [0, 1], so a too-high foot lowers the profile less
// than a too-low one raises it (Theorem 1 covers only the linear law, weight 1).
//
// Everything is allocated in the constructor; learn() allocates nothing and throws
// nothing. Bad data are counted instead: samples beyond n_bar are ignored, and a
// non-finite sample ends the pass there (the rest is treated as not measured).
#include <cstddef>
#include <span>

#include <Eigen/Dense>

namespace fesctl::ilc {

struct LearnerOptions {
  double u_min = 0.0;  ///< normalised pulse width range of §3
  double u_max = 1.0;
  double high_angle_weight = 1.0;  ///< §6 asymmetric law; 1 = linear law (1)
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

struct LearnerFaults {
  std::size_t excess_samples = 0;     ///< samples beyond n_bar that were ignored
  std::size_t non_finite_samples = 0; ///< passes cut at a NaN/Inf sample
  std::size_t clipped_inputs = 0;     ///< profile entries saturated at u_min / u_max
};

class VariablePassLengthLearner {
 public:
  /// L and Q are n_bar x n_bar, reference and first_profile of length n_bar. The first
  /// profile is clipped into [u_min, u_max]. Throws on size mismatch or bad options.
  VariablePassLengthLearner(Eigen::MatrixXd L, Eigen::MatrixXd Q, Eigen::VectorXd reference,
                            const Eigen::VectorXd& first_profile, LearnerOptions options = {});

  /// The profile u_j to apply in the next pass (u(1-phi) .. u(n_bar-phi)).
  const Eigen::VectorXd& profile() const { return u_; }
  /// One learning step from the first n_j = y_first_samples.size() samples of the pass
  /// just run with profile(); afterwards profile() is u_{j+1}.
  void learn(std::span<const double> y_first_samples) noexcept;
  /// ||H_{n_j} e_j||_1 of the last learn() call.
  double last_error_l1() const { return last_error_l1_; }
  /// n_j used in the last learn() call.
  int last_pass_length() const { return last_pass_length_; }
  int pass_length_max() const { return static_cast<int>(r_.size()); }
  const Eigen::VectorXd& reference() const { return r_; }
  const LearnerFaults& faults() const { return faults_; }

 private:
  Eigen::MatrixXd L_;
  Eigen::MatrixXd Q_;
  Eigen::VectorXd r_;
  LearnerOptions options_;
  Eigen::VectorXd u_;
  Eigen::VectorXd e_masked_;  // H_{n_j} w(e_j)
  Eigen::VectorXd work_;      // u_j + L H e
  double last_error_l1_ = 0.0;
  int last_pass_length_ = 0;
  LearnerFaults faults_;
};

}  // namespace fesctl::ilc
