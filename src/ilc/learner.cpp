#include "fesctl/ilc/learner.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::ilc {

void LearnerOptions::validate() const {
  if (!std::isfinite(u_min) || !std::isfinite(u_max) || !(u_min < u_max))
    throw std::invalid_argument("LearnerOptions: need finite u_min < u_max, got u_min = " +
                                std::to_string(u_min) + ", u_max = " + std::to_string(u_max));
  if (!(high_angle_weight >= 0.0 && high_angle_weight <= 1.0))
    throw std::invalid_argument("LearnerOptions.high_angle_weight must be in [0, 1], got " +
                                std::to_string(high_angle_weight));
}

VariablePassLengthLearner::VariablePassLengthLearner(Eigen::MatrixXd L, Eigen::MatrixXd Q,
                                                     Eigen::VectorXd reference,
                                                     const Eigen::VectorXd& first_profile,
                                                     LearnerOptions options)
    : L_(std::move(L)), Q_(std::move(Q)), r_(std::move(reference)), options_(options) {
  options_.validate();
  const Eigen::Index n = r_.size();
  if (n < 1) throw std::invalid_argument("VariablePassLengthLearner: empty reference");
  if (L_.rows() != n || L_.cols() != n || Q_.rows() != n || Q_.cols() != n ||
      first_profile.size() != n)
    throw std::invalid_argument("VariablePassLengthLearner: L, Q must be " + std::to_string(n) +
                                "x" + std::to_string(n) + " and the first profile of length " +
                                std::to_string(n) + " (the reference's)");
  if (!L_.allFinite() || !Q_.allFinite() || !r_.allFinite() || !first_profile.allFinite())
    throw std::invalid_argument("VariablePassLengthLearner: non-finite L, Q, reference or profile");
  u_ = first_profile.cwiseMax(options_.u_min).cwiseMin(options_.u_max);
  e_masked_ = Eigen::VectorXd::Zero(n);
  work_ = Eigen::VectorXd::Zero(n);
}

void VariablePassLengthLearner::learn(std::span<const double> y_first_samples) noexcept {
  const Eigen::Index n_bar = r_.size();
  Eigen::Index n = static_cast<Eigen::Index>(y_first_samples.size());
  if (n > n_bar) {
    faults_.excess_samples += static_cast<std::size_t>(n - n_bar);
    n = n_bar;
  }
  for (Eigen::Index k = 0; k < n; ++k)
    if (!std::isfinite(y_first_samples[static_cast<std::size_t>(k)])) {
      ++faults_.non_finite_samples;
      n = k;
      break;
    }
  // H_{n_j} w(e_j): the unmeasured samples count as zero error (1).
  double l1 = 0.0;
  for (Eigen::Index k = 0; k < n_bar; ++k) {
    if (k < n) {
      const double e = r_(k) - y_first_samples[static_cast<std::size_t>(k)];
      l1 += std::abs(e);
      e_masked_(k) = e < 0.0 ? options_.high_angle_weight * e : e;
    } else {
      e_masked_(k) = 0.0;
    }
  }
  last_error_l1_ = l1;
  last_pass_length_ = static_cast<int>(n);
  work_ = u_;
  work_.noalias() += L_.leftCols(n) * e_masked_.head(n);
  u_.noalias() = Q_ * work_;  // (1)
  for (Eigen::Index k = 0; k < n_bar; ++k) {
    if (u_(k) < options_.u_min) {
      u_(k) = options_.u_min;
      ++faults_.clipped_inputs;
    } else if (u_(k) > options_.u_max) {
      u_(k) = options_.u_max;
      ++faults_.clipped_inputs;
    }
  }
}

}  // namespace fesctl::ilc
