#include "fesctl/ilc/full_pass_condition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "fesctl/ilc/learning_matrices.hpp"
#include "fesctl/ilc/lifted_system.hpp"
#include "fesctl/ilc/q_filter.hpp"
#include "fesctl/ilc/test_models.hpp"

namespace fesctl::ilc {
namespace {

Eigen::MatrixXd seed_P(int n) {
  const std::vector<double> h = test::seed_model_markov(n + 10);
  return lifted_matrix(h, 10, n);
}

TEST(FullPassCondition, MarginByHand) {
  // Hand: r - c(next) = 0.5 - 0.1, 0.6 - 0.45, 0.7 - 0.2 = 0.4, 0.15, 0.5: Delta 0.15 at k = 2.
  const std::vector<double> r{0.5, 0.6, 0.7, 0.8};
  const std::vector<double> c{0.0, 0.1, 0.45, 0.2};
  const PassMargin m = pass_margin(r, c);
  EXPECT_DOUBLE_EQ(m.delta, 0.15);
  EXPECT_EQ(m.sample, 2);
  EXPECT_THROW(pass_margin(r, std::vector<double>{0.0, 0.1}), std::invalid_argument);
  EXPECT_THROW(pass_margin(std::vector<double>{0.5}, std::vector<double>{0.0}), std::invalid_argument);
}

TEST(FullPassCondition, RecordStepsByHand) {
  // Hand: steps +0.3, -0.1, +0.05 and, in the second pass, -0.25: rise 0.3, fall 0.25.
  const OutputSteps s = record_output_steps({{0.0, 0.3, 0.2, 0.25}, {0.5, 0.25}, {0.9}});
  EXPECT_NEAR(s.rise, 0.3, 1e-15);
  EXPECT_NEAR(s.fall, 0.25, 1e-15);
}

TEST(FullPassCondition, BoundOfATwoByTwoPlantByHand) {
  // Hand: P = [1 0; 0.5 1], Q = I, w in [0, 1]^2: y(2) - y(1) = -0.5 w1 + w2, largest rise 1
  // (w = (0, 1)), largest fall 0.5 (w = (1, 0)).
  Eigen::MatrixXd P(2, 2);
  P << 1.0, 0.0, 0.5, 1.0;
  const OutputSteps s = output_step_bound(P, Eigen::MatrixXd::Identity(2, 2), 0.0, 1.0);
  EXPECT_DOUBLE_EQ(s.rise, 1.0);
  EXPECT_DOUBLE_EQ(s.fall, 0.5);
  EXPECT_THROW(output_step_bound(P, Eigen::MatrixXd::Identity(3, 3), 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(output_step_bound(P, Eigen::MatrixXd::Identity(2, 2), 1.0, 0.0), std::invalid_argument);
}

TEST(FullPassCondition, PlantOnlyBoundOfTheSeedModelByHand) {
  // Hand, (7) with phi = 10: P(k, i) = p(k - i), p(0) = 1.0494, p(1) = c = 0.01269,
  // p(m) = c 0.9816^(m-1). Row difference: +p(0) at l = k+1 (the rise), p(1) - p(0) and
  // p(m+1) - p(m) = -0.0184 c 0.9816^(m-1) (m = 1 .. n-2) below it: the last row falls by
  // p(0) - p(1) + c (1 - 0.9816^(n-2)).
  const int n = 40;
  const double c = 0.9816 * 1.0494 - 1.0174;
  const OutputSteps s = output_step_bound(seed_P(n), Eigen::MatrixXd::Identity(n, n), 0.0, 1.0);
  EXPECT_NEAR(s.rise, 1.0494, 1e-12);
  EXPECT_NEAR(s.fall, 1.0494 - c + c * (1.0 - std::pow(0.9816, n - 2)), 1e-12);
}

TEST(FullPassCondition, QBandwidthBoundMatchesNumpy) {
  // Second method: numpy/scipy (butter(2, 5/25), filtfilt of an impulse, P Q, row
  // differences; the script is in docs/ilc.md, "The full-pass condition"):
  // rise 0.2529870711437734, fall 0.24491815567176334 for n = 40 and the truncated Q.
  const int n = 40;
  const OutputSteps s = output_step_bound(seed_P(n), zero_phase_q_filter(n), 0.0, 1.0);
  EXPECT_NEAR(s.rise, 0.2529870711437734, 1e-9);
  EXPECT_NEAR(s.fall, 0.24491815567176334, 1e-9);
}

TEST(FullPassCondition, BoundHoldsForRandomInputsAndIsAttained) {
  // Property: no w in the box changes y = P Q w by more than the bound in one sample, and
  // the vertex w_l = (d_l > 0 ? u_max : u_min) of the worst row attains it.
  const int n = 30;
  QFilterOptions q;
  q.edge = QEdge::row_normalised;
  const Eigen::MatrixXd P = seed_P(n), Q = zero_phase_q_filter(n, q), M = P * Q;
  const double u_min = 0.1, u_max = 0.9;
  const OutputSteps bound = output_step_bound(P, Q, u_min, u_max);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> in(u_min, u_max);
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::VectorXd w(n);
    for (int l = 0; l < n; ++l) w(l) = trial % 2 == 0 ? in(rng) : (in(rng) > 0.5 ? u_max : u_min);
    const Eigen::VectorXd y = M * w;
    for (int k = 0; k + 1 < n; ++k) {
      EXPECT_LE(y(k + 1) - y(k), bound.rise + 1e-12);
      EXPECT_LE(y(k) - y(k + 1), bound.fall + 1e-12);
    }
  }
  double attained = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    Eigen::VectorXd w(n);
    for (int l = 0; l < n; ++l) w(l) = M(k, l) - M(k + 1, l) > 0.0 ? u_max : u_min;
    const Eigen::VectorXd y = M * w;
    attained = std::max(attained, y(k) - y(k + 1));
  }
  EXPECT_NEAR(attained, bound.fall, 1e-12);
  const std::vector<double> per_sample = output_fall_bound_per_sample(P, Q, u_min, u_max);
  ASSERT_EQ(per_sample.size(), static_cast<std::size_t>(n - 1));
  EXPECT_DOUBLE_EQ(*std::max_element(per_sample.begin(), per_sample.end()), bound.fall);
}

TEST(FullPassCondition, PerSampleFormIsSharperThanTheUniformOne) {
  // Hand: P = [1 0 0; 0.5 1 0; 0.25 0.5 1], Q = I, w in [0, 1]^3. Row differences
  // (-0.5, 1, 0) and (-0.25, -0.5, 1): falls 0.5 and 0.75 (delta_y = 0.75). With
  // r = (1, 1, 1), c = (0, 0.6, 0.2): gaps r(k) - c(k+1) = 0.4 and 0.8, per-sample margins
  // 0.4 - 0.5 < 0: fails. With c(2) = 0.45: gaps 0.55 and 0.8 (Delta = 0.55 < delta_y, the
  // uniform form fails), margins 0.05 and 0.05: the per-sample form holds.
  Eigen::MatrixXd P(3, 3);
  P << 1.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.25, 0.5, 1.0;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(3, 3);
  const std::vector<double> fall = output_fall_bound_per_sample(P, I, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(fall[0], 0.5);
  EXPECT_DOUBLE_EQ(fall[1], 0.75);
  const std::vector<double> r{1.0, 1.0, 1.0};
  const FullPassCondition tight =
      full_pass_condition(P, 0.5 * I, I, r, std::vector<double>{0.0, 0.6, 0.2}, {});
  EXPECT_FALSE(tight.holds_by_bound());
  const FullPassCondition sharper =
      full_pass_condition(P, 0.5 * I, I, r, std::vector<double>{0.0, 0.45, 0.2}, {});
  EXPECT_FALSE(sharper.holds_uniformly_by_bound());
  EXPECT_NEAR(sharper.margin_after_fall, 0.05, 1e-15);
  EXPECT_LT(sharper.gamma, 1.0);
  EXPECT_TRUE(sharper.holds_by_bound());
}

TEST(FullPassCondition, VerdictNeedsBothInequalities) {
  // Hand: the 2x2 plant, fall bound 0.5 (above). Delta 0.6 with L = 0.8 I (gamma 0.6)
  // holds; Delta 0.4 does not; L = 2 I (gamma |1-2| + 2 * 0.5 = 2) does not either.
  Eigen::MatrixXd P(2, 2);
  P << 1.0, 0.0, 0.5, 1.0;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2);
  const std::vector<double> r{0.8, 0.8};
  const std::vector<double> wide{0.0, 0.2};
  const std::vector<double> narrow{0.0, 0.4};
  const FullPassCondition ok = full_pass_condition(P, 0.8 * I, I, r, wide, {});
  EXPECT_NEAR(ok.gamma, 0.6, 1e-15);
  EXPECT_TRUE(ok.holds_by_bound());
  EXPECT_FALSE(ok.holds_by_record().has_value());
  EXPECT_FALSE(full_pass_condition(P, 0.8 * I, I, r, narrow, {}).holds_by_bound());
  EXPECT_FALSE(full_pass_condition(P, 2.0 * I, I, r, wide, {}).holds_by_bound());
  // A record whose fall (0.7) exceeds Delta (0.6) fails by the record only.
  const FullPassCondition rec = full_pass_condition(P, 0.8 * I, I, r, wide, {{0.9, 0.2}});
  EXPECT_TRUE(rec.holds_by_bound());
  EXPECT_EQ(rec.holds_by_record(), std::optional<bool>(false));
  EXPECT_EQ(rec.to_json().at("holds_by_record"), false);
  EXPECT_NEAR(rec.to_json().at("delta_y_record_fall").get<double>(), 0.7, 1e-15);
}

}  // namespace
}  // namespace fesctl::ilc
