#include "fesctl/ilc/full_pass_condition.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include <string>
#include <vector>

#include "fesctl/ilc/convergence.hpp"

namespace fesctl::ilc {

PassMargin pass_margin(std::span<const double> reference, std::span<const double> toe_contact) {
  if (reference.size() != toe_contact.size()) {
    throw std::invalid_argument("reference has " + std::to_string(reference.size()) +
                                " samples, toe-contact curve " + std::to_string(toe_contact.size()) +
                                ": they must match");
  }
  if (reference.size() < 2) {
    throw std::invalid_argument("reference has " + std::to_string(reference.size()) +
                                " samples: Delta needs at least 2");
  }
  PassMargin m;
  m.delta = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < reference.size(); ++k) {
    const double gap = reference[k] - toe_contact[k + 1];
    if (gap < m.delta) {
      m.delta = gap;
      m.sample = static_cast<int>(k) + 1;
    }
  }
  return m;
}

OutputSteps record_output_steps(const std::vector<std::vector<double>>& passes) {
  OutputSteps s;
  for (const std::vector<double>& y : passes) {
    for (std::size_t k = 0; k + 1 < y.size(); ++k) {
      s.rise = std::max(s.rise, y[k + 1] - y[k]);
      s.fall = std::max(s.fall, y[k] - y[k + 1]);
    }
  }
  return s;
}

namespace {

void check_bound_arguments(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q, double u_min, double u_max) {
  if (P.rows() != P.cols() || Q.rows() != Q.cols() || P.cols() != Q.rows()) {
    throw std::invalid_argument("P is " + std::to_string(P.rows()) + "x" + std::to_string(P.cols()) + ", Q " +
                                std::to_string(Q.rows()) + "x" + std::to_string(Q.cols()) +
                                ": both must be square of the same size");
  }
  if (!(u_max >= u_min)) {
    throw std::invalid_argument("u_max = " + std::to_string(u_max) +
                                " is below u_min = " + std::to_string(u_min));
  }
}

}  // namespace

std::vector<double> output_fall_bound_per_sample(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q,
                                                 double u_min, double u_max) {
  check_bound_arguments(P, Q, u_min, u_max);
  const Eigen::MatrixXd M = P * Q;
  std::vector<double> fall;
  for (Eigen::Index k = 0; k + 1 < M.rows(); ++k) {
    double f = 0.0;
    for (Eigen::Index l = 0; l < M.cols(); ++l) {
      const double d = M(k + 1, l) - M(k, l);
      f += std::max(-d * u_max, -d * u_min);
    }
    fall.push_back(f);
  }
  return fall;
}

OutputSteps output_step_bound(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q, double u_min,
                              double u_max) {
  check_bound_arguments(P, Q, u_min, u_max);
  const Eigen::MatrixXd M = P * Q;
  OutputSteps s;
  for (Eigen::Index k = 0; k + 1 < M.rows(); ++k) {
    double rise = 0.0;
    double fall = 0.0;
    for (Eigen::Index l = 0; l < M.cols(); ++l) {
      const double d = M(k + 1, l) - M(k, l);  // y(k+1) - y(k) = sum_l d_l w_l
      rise += std::max(d * u_max, d * u_min);
      fall += std::max(-d * u_max, -d * u_min);
    }
    s.rise = std::max(s.rise, rise);
    s.fall = std::max(s.fall, fall);
  }
  return s;
}

std::optional<bool> FullPassCondition::holds_by_record() const {
  if (!record) return std::nullopt;
  return record->fall < margin.delta && gamma < 1.0;
}

nlohmann::json FullPassCondition::to_json() const {
  nlohmann::json j;
  j["pass_length"] = pass_length;
  j["Delta"] = margin.delta;
  j["Delta_sample"] = margin.sample;
  j["gamma"] = gamma;
  j["delta_y_bound_fall"] = bound.fall;
  j["delta_y_bound_rise"] = bound.rise;
  j["delta_y_plant_only_fall"] = bound_plant_only.fall;
  j["delta_y_plant_only_rise"] = bound_plant_only.rise;
  j["margin_after_fall"] = margin_after_fall;
  j["margin_after_fall_sample"] = margin_after_fall_sample;
  j["holds_uniformly_by_bound"] = holds_uniformly_by_bound();
  j["holds_by_bound"] = holds_by_bound();
  if (record) {
    j["delta_y_record_fall"] = record->fall;
    j["delta_y_record_rise"] = record->rise;
    j["holds_by_record"] = *holds_by_record();
  }
  return j;
}

FullPassCondition full_pass_condition(const Eigen::MatrixXd& P, const Eigen::MatrixXd& L,
                                      const Eigen::MatrixXd& Q, std::span<const double> reference,
                                      std::span<const double> toe_contact,
                                      const std::vector<std::vector<double>>& passes, double u_min,
                                      double u_max) {
  if (static_cast<std::size_t>(P.rows()) != reference.size()) {
    throw std::invalid_argument("P is " + std::to_string(P.rows()) + "x" + std::to_string(P.cols()) +
                                " but the reference has " + std::to_string(reference.size()) + " samples");
  }
  FullPassCondition c;
  c.pass_length = static_cast<int>(reference.size());
  c.margin = pass_margin(reference, toe_contact);
  c.gamma = convergence_gamma(P, L);
  c.bound = output_step_bound(P, Q, u_min, u_max);
  c.bound_plant_only = output_step_bound(P, Eigen::MatrixXd::Identity(P.rows(), P.cols()), u_min, u_max);
  const std::vector<double> fall = output_fall_bound_per_sample(P, Q, u_min, u_max);
  c.margin_after_fall = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < fall.size(); ++k) {
    const double m = reference[k] - toe_contact[k + 1] - fall[k];
    if (m < c.margin_after_fall) {
      c.margin_after_fall = m;
      c.margin_after_fall_sample = static_cast<int>(k) + 1;
    }
  }
  if (!passes.empty()) c.record = record_output_steps(passes);
  return c;
}

}  // namespace fesctl::ilc
