#include "fesctl/ilc/learner.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "allocation_counter.hpp"
#include "fesctl/ilc/error_dynamics.hpp"
#include "fesctl/ilc/learning_matrices.hpp"
#include "fesctl/ilc/lifted_system.hpp"
#include "fesctl/ilc/q_filter.hpp"
#include "fesctl/ilc/test_models.hpp"

namespace fesctl::ilc {
namespace {

constexpr int kN = 40;

struct Fixture {
  Eigen::MatrixXd P = lifted_matrix(test::seed_model_markov(kN + 10), 10, kN);
  Eigen::MatrixXd Q = zero_phase_q_filter(kN);
  Eigen::MatrixXd L = diagonal_learning_matrix(kN, 0.6);
  Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(kN, 0.1, 0.5);
  Eigen::VectorXd u1 = Eigen::VectorXd::Constant(kN, 0.05);
};

std::vector<double> to_std(const Eigen::VectorXd& y, int n) {
  return std::vector<double>(y.data(), y.data() + n);
}

TEST(Learner, AgreesWithTheLawOnTheLiftedPlant) {
  // Second method: simulate_learning iterates (1) with matrices; the learner must give
  // the same profiles from the measured first n_j samples only.
  Fixture f;
  const std::vector<int> lengths{12, 25, 40, 33, 40};
  std::size_t pass = 0;
  const auto rule = [&](const Eigen::VectorXd&) { return lengths[pass++]; };
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(kN);
  const std::vector<LearningPass> reference =
      simulate_learning(f.P, v, f.r, f.Q, f.L, f.u1, 5, rule);
  VariablePassLengthLearner learner(f.L, f.Q, f.r, f.u1);
  for (std::size_t j = 0; j + 1 < reference.size(); ++j) {
    ASSERT_TRUE(learner.profile().isApprox(reference[j].u, 1e-12)) << j;
    const Eigen::VectorXd y = f.P * learner.profile() + v;
    learner.learn(to_std(y, reference[j].pass_length));
    EXPECT_NEAR(learner.last_error_l1(), reference[j].error_l1_measured, 1e-12);
    EXPECT_EQ(learner.last_pass_length(), reference[j].pass_length);
    EXPECT_TRUE(learner.profile().isApprox(reference[j + 1].u, 1e-12)) << j;
  }
}

TEST(Learner, LearningStepAllocatesNothing) {
  Fixture f;
  VariablePassLengthLearner learner(f.L, f.Q, f.r, f.u1);
  const std::vector<double> y(kN, 0.2);
  fesctl::testing::AllocationCounter counter;
  for (int n : {1, 17, 40, 0}) learner.learn(std::span<const double>(y.data(), static_cast<std::size_t>(n)));
  EXPECT_EQ(counter.count(), 0u);
}

TEST(Learner, ProfileIsClippedToTheNormalisedRange) {
  Fixture f;
  VariablePassLengthLearner learner(diagonal_learning_matrix(kN, 5.0), identity_q_filter(kN),
                                    Eigen::VectorXd::Constant(kN, 0.5),
                                    Eigen::VectorXd::Constant(kN, 2.0));
  EXPECT_EQ(learner.profile().maxCoeff(), 1.0);  // first profile clipped
  learner.learn(std::vector<double>(kN, 0.0));   // e = 0.5, u + 2.5 -> clipped to 1
  EXPECT_EQ(learner.profile().maxCoeff(), 1.0);
  learner.learn(std::vector<double>(kN, 1.0));  // e = -0.5, u - 2.5 -> clipped to 0
  EXPECT_EQ(learner.profile().minCoeff(), 0.0);
  EXPECT_EQ(learner.faults().clipped_inputs, 2u * kN);
}

TEST(Learner, AsymmetricLawReactsLessToTooHighAngles) {
  // §6: with weight 0.25 a foot 0.1 too high lowers u by 0.25 lambda 0.1, a foot 0.1 too
  // low raises it by lambda 0.1 (Q = I, L = lambda I, hand).
  LearnerOptions options;
  options.high_angle_weight = 0.25;
  const Eigen::VectorXd r = Eigen::VectorXd::Constant(4, 0.5);
  const Eigen::VectorXd u1 = Eigen::VectorXd::Constant(4, 0.5);
  VariablePassLengthLearner learner(diagonal_learning_matrix(4, 0.8), identity_q_filter(4), r,
                                    u1, options);
  learner.learn(std::vector<double>{0.6, 0.4, 0.6, 0.4});
  Eigen::VectorXd expected(4);
  expected << 0.5 - 0.25 * 0.8 * 0.1, 0.5 + 0.8 * 0.1, 0.5 - 0.25 * 0.8 * 0.1, 0.5 + 0.8 * 0.1;
  EXPECT_TRUE(learner.profile().isApprox(expected, 1e-14));
  EXPECT_NEAR(learner.last_error_l1(), 0.4, 1e-14);
}

TEST(Learner, BadSamplesAreCountedNotThrown) {
  Fixture f;
  VariablePassLengthLearner learner(f.L, identity_q_filter(kN), f.r, f.u1);
  std::vector<double> y(kN + 5, 0.0);
  learner.learn(y);
  EXPECT_EQ(learner.last_pass_length(), kN);
  EXPECT_EQ(learner.faults().excess_samples, 5u);
  y.assign(10, 0.0);
  y[6] = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd before = learner.profile();
  learner.learn(y);
  EXPECT_EQ(learner.last_pass_length(), 6);
  EXPECT_EQ(learner.faults().non_finite_samples, 1u);
  EXPECT_TRUE(learner.profile().tail(kN - 6).isApprox(before.tail(kN - 6)));
}

TEST(Learner, ConstructionRejectsBadSizesAndOptions) {
  Fixture f;
  EXPECT_THROW(VariablePassLengthLearner(f.L, f.Q, Eigen::VectorXd::Zero(3), f.u1),
               std::invalid_argument);
  LearnerOptions bad;
  bad.high_angle_weight = 1.5;
  try {
    VariablePassLengthLearner(f.L, f.Q, f.r, f.u1, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("high_angle_weight"), std::string::npos);
  }
}

}  // namespace
}  // namespace fesctl::ilc
