#include "fesctl/ilc/learning_matrices.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "fesctl/ilc/lifted_system.hpp"
#include "fesctl/ilc/test_models.hpp"

namespace fesctl::ilc {
namespace {

TEST(LearningMatrices, DiagonalIsLambdaTimesIdentity) {
  const Eigen::MatrixXd L = diagonal_learning_matrix(4, 0.6);
  EXPECT_TRUE(L.isApprox(0.6 * Eigen::MatrixXd::Identity(4, 4)));
  EXPECT_THROW(diagonal_learning_matrix(0, 0.6), std::invalid_argument);
}

TEST(LearningMatrices, InversionBasedMatrixFollowsThePrintedStructure) {
  // Hand, §4 for n = 4: diagonal l1; first subdiagonal l2; second (n-2) l2/(n-1) = 2/3 l2;
  // corner l2/(n-1) = 1/3 l2.
  const double l1 = 0.9, l2 = -0.03;
  Eigen::MatrixXd expected(4, 4);
  expected << l1, 0, 0, 0,
              l2, l1, 0, 0,
              2.0 / 3.0 * l2, l2, l1, 0,
              1.0 / 3.0 * l2, 2.0 / 3.0 * l2, l2, l1;
  EXPECT_TRUE(inversion_learning_matrix(4, l1, l2).isApprox(expected, 1e-15));
  EXPECT_THROW(inversion_learning_matrix(1, l1, l2), std::invalid_argument);
}

TEST(LearningMatrices, InversionBasedMatrixApproximatesTheModelInverseOfTheSeedModel) {
  // §4: L_inv(0.9, -0.01) ~ P^-1 for (7). Hand: P^-1 is Toeplitz with the series of
  // (1 - 0.9816 q^-1)/(1.0494 - 1.0174 q^-1): 1/1.0494 = 0.952925 on the diagonal and
  // (1/1.0494)(1.0174/1.0494 - 0.9816) = -0.011524 below it (Octave inv(P) agrees).
  const int n = 40;
  const Eigen::MatrixXd P = lifted_matrix(test::seed_model_markov(n + 10), 10, n);
  const Eigen::MatrixXd Pinv = model_inverse(P);
  EXPECT_NEAR(Pinv(0, 0), 0.952925, 1e-6);
  EXPECT_NEAR(Pinv(1, 0), -0.011524, 1e-6);
  EXPECT_TRUE((P * Pinv).isIdentity(1e-12));
  const Eigen::MatrixXd Linv = inversion_learning_matrix(n, 0.9, -0.01);
  // Octave: norm(Linv - inv(P), 1) = 0.1179 against norm(inv(P), 1) = 1.2179.
  const double distance = (Linv - Pinv).cwiseAbs().colwise().sum().maxCoeff();
  EXPECT_NEAR(distance, 0.1179, 5e-4);
  EXPECT_LT(distance, 0.1 * Pinv.cwiseAbs().colwise().sum().maxCoeff());
}

TEST(LearningMatrices, ModelInverseRejectsSingularLiftedMatrix) {
  // Phase lead 9 < relative degree 10: zero diagonal, singular P.
  const Eigen::MatrixXd P = lifted_matrix(test::seed_model_markov(30), 9, 10);
  EXPECT_THROW(model_inverse(P), std::invalid_argument);
  EXPECT_THROW(model_inverse(Eigen::MatrixXd(2, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ilc
