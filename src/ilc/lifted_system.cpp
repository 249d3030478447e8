#include "fesctl/ilc/lifted_system.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::ilc {

int relative_degree(std::span<const double> markov_h, double relative_tol) {
  double largest = 0.0;
  for (double h : markov_h) {
    if (!std::isfinite(h)) throw std::invalid_argument("relative_degree: non-finite Markov parameter");
    largest = std::max(largest, std::abs(h));
  }
  if (largest == 0.0) throw std::invalid_argument("relative_degree: all Markov parameters are zero");
  for (std::size_t d = 0; d < markov_h.size(); ++d)
    if (std::abs(markov_h[d]) > relative_tol * largest) return static_cast<int>(d);
  return 0;  // unreachable: largest > 0
}

namespace {
void check_window(int phase_lead, int pass_length, std::size_t markov_count, const char* who) {
  if (pass_length < 1)
    throw std::invalid_argument(std::string(who) + ": pass_length must be >= 1, got " +
                                std::to_string(pass_length));
  if (phase_lead < 0)
    throw std::invalid_argument(std::string(who) + ": phase_lead must be >= 0, got " +
                                std::to_string(phase_lead));
  const std::size_t needed = static_cast<std::size_t>(pass_length + phase_lead);
  if (markov_count < needed)
    throw std::invalid_argument(std::string(who) + ": need " + std::to_string(needed) +
                                " Markov parameters (pass_length + phase_lead), got " +
                                std::to_string(markov_count));
}
}  // namespace

Eigen::MatrixXd lifted_matrix(std::span<const double> markov_h, int phase_lead,
                              int pass_length) {
  check_window(phase_lead, pass_length, markov_h.size(), "lifted_matrix");
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(pass_length, pass_length);
  for (int k = 0; k < pass_length; ++k)
    for (int i = 0; i < pass_length; ++i) {
      const int d = k - i + phase_lead;  // (3): P(k, i) = h_{k-i+phi}
      if (d >= 0) P(k, i) = markov_h[static_cast<std::size_t>(d)];
    }
  return P;
}

Eigen::MatrixXd lifted_matrix_time_varying(
    const std::vector<std::vector<double>>& markov_per_sample, int phase_lead) {
  const int n = static_cast<int>(markov_per_sample.size());
  if (n < 1) throw std::invalid_argument("lifted_matrix_time_varying: no models given");
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    const std::vector<double>& h = markov_per_sample[static_cast<std::size_t>(k)];
    if (h.size() < static_cast<std::size_t>(k + phase_lead + 1))
      throw std::invalid_argument("lifted_matrix_time_varying: model of sample " +
                                  std::to_string(k + 1) + " has " + std::to_string(h.size()) +
                                  " Markov parameters, needs " +
                                  std::to_string(k + phase_lead + 1));
    check_window(phase_lead, 1, h.size(), "lifted_matrix_time_varying");
    for (int i = 0; i < n; ++i) {
      const int d = k - i + phase_lead;
      if (d >= 0) P(k, i) = h[static_cast<std::size_t>(d)];
    }
  }
  return P;
}

Eigen::MatrixXd masking_matrix(int pass_length_max, int pass_length) {
  if (pass_length_max < 1)
    throw std::invalid_argument("masking_matrix: pass_length_max must be >= 1, got " +
                                std::to_string(pass_length_max));
  if (pass_length < 0 || pass_length > pass_length_max)
    throw std::invalid_argument("masking_matrix: pass_length must be in [0, " +
                                std::to_string(pass_length_max) + "], got " +
                                std::to_string(pass_length));
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(pass_length_max, pass_length_max);
  H.topLeftCorner(pass_length, pass_length).setIdentity();
  return H;
}

}  // namespace fesctl::ilc
