#include "fesctl/ilc/lifted_model.hpp"

#include <gtest/gtest.h>

#include "fesctl/ilc/lifted_system.hpp"
#include "fesctl/ilc/test_models.hpp"

namespace fesctl::ilc {
namespace {

model::TransferFunction seed_model() {
  // (7): G(z) = (1.0494 z - 1.0174)/(z - 0.9816) z^-10 = q^-10 (1.0494 - 1.0174 q^-1)/(1 - 0.9816 q^-1)
  return model::TransferFunction({1.0494, -1.0174}, {1.0, -0.9816}, 10, 0.02);
}

TEST(LiftedModel, SeedModelMatchesHandWrittenMarkovParameters) {
  EXPECT_EQ(relative_degree(seed_model()), 10);
  const Eigen::MatrixXd P = lifted_matrix(seed_model(), 40);
  const Eigen::MatrixXd expected = lifted_matrix(test::seed_model_markov(50), 10, 40);
  EXPECT_TRUE(P.isApprox(expected, 1e-12));
  EXPECT_NEAR(P(0, 0), 1.0494, 1e-12);
  EXPECT_NEAR(P(1, 0), 0.9816 * 1.0494 - 1.0174, 1e-12);
}

TEST(LiftedModel, LeadingZerosOfBAddToTheRelativeDegree) {
  const model::TransferFunction G({0.0, 0.0, 0.5}, {1.0, -0.5}, 1, 0.02);
  EXPECT_EQ(relative_degree(G), 3);
  const Eigen::MatrixXd P = lifted_matrix(G, 3);
  EXPECT_NEAR(P(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(P(1, 0), 0.25, 1e-15);
  // An explicit phase lead overrides the default.
  EXPECT_NEAR(lifted_matrix(G, 3, 2)(0, 0), 0.0, 1e-15);
}

}  // namespace
}  // namespace fesctl::ilc
