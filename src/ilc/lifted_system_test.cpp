#include "fesctl/ilc/lifted_system.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "fesctl/ilc/test_models.hpp"

namespace fesctl::ilc {
namespace {

// Hand: h = 0, 0, 1, 0.5, 0.25, 0.125 (delay 2, pole 0.5).
const std::vector<double> kMarkov{0.0, 0.0, 1.0, 0.5, 0.25, 0.125};

TEST(LiftedSystem, RelativeDegreeIsFirstNonZeroMarkovParameter) {
  EXPECT_EQ(relative_degree(kMarkov), 2);
  EXPECT_EQ(relative_degree(test::seed_model_markov(30)), 10);
  const std::vector<double> zeros(4, 0.0);
  EXPECT_THROW(relative_degree(zeros), std::invalid_argument);
}

TEST(LiftedSystem, PhaseLeadEqualToRelativeDegreeGivesLowerTriangularToeplitz) {
  // Hand, (3): P = [p1 0 0; p2 p1 0; p3 p2 p1] with p_i = h_{m+i-1}.
  const Eigen::MatrixXd P = lifted_matrix(kMarkov, 2, 3);
  Eigen::MatrixXd expected(3, 3);
  expected << 1.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.25, 0.5, 1.0;
  EXPECT_TRUE(P.isApprox(expected, 1e-15)) << P;
}

TEST(LiftedSystem, PhaseLeadBelowRelativeDegreeGivesZeroDiagonal) {
  // Hand: P(k, i) = h_{k-i+1}: the diagonal is h_1 = 0, so u_j(k) cannot reach y_j(k).
  const Eigen::MatrixXd P = lifted_matrix(kMarkov, 1, 3);
  Eigen::MatrixXd expected(3, 3);
  expected << 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 1.0, 0.0;
  EXPECT_TRUE(P.isApprox(expected, 1e-15)) << P;
}

TEST(LiftedSystem, PhaseLeadAboveRelativeDegreeReachesAboveTheDiagonal) {
  // Hand: P(k, i) = h_{k-i+3}: superdiagonal h_2 = 1, diagonal h_3 = 0.5.
  const Eigen::MatrixXd P = lifted_matrix(kMarkov, 3, 3);
  Eigen::MatrixXd expected(3, 3);
  expected << 0.5, 1.0, 0.0, 0.25, 0.5, 1.0, 0.125, 0.25, 0.5;
  EXPECT_TRUE(P.isApprox(expected, 1e-15)) << P;
}

TEST(LiftedSystem, LiftedMatrixReproducesConvolutionWithPhaseLead) {
  // Second method: simulate y(k) = sum_t h_{k-t} u(t) with u applied from t = 1 - phi.
  const std::vector<double> h = test::seed_model_markov(60);
  const int n = 40, phi = 10;
  const Eigen::MatrixXd P = lifted_matrix(h, phi, n);
  Eigen::VectorXd u(n);
  for (int i = 0; i < n; ++i) u(i) = 0.3 + 0.2 * std::sin(0.3 * i);
  for (int k = 1; k <= n; ++k) {
    double y = 0.0;
    for (int i = 1; i <= n; ++i) {  // u_j(i) = u(t = i - phi)
      const int t = i - phi;
      if (k - t >= 0) y += h[static_cast<std::size_t>(k - t)] * u(i - 1);
    }
    EXPECT_NEAR((P * u)(k - 1), y, 1e-12) << "k = " << k;
  }
}

TEST(LiftedSystem, TimeVaryingModelsFillRowsAndConstantModelsGiveToeplitz) {
  const std::vector<std::vector<double>> same(3, kMarkov);
  EXPECT_TRUE(lifted_matrix_time_varying(same, 2).isApprox(lifted_matrix(kMarkov, 2, 3)));
  // Hand: row k uses the gain g_k on the model: P(k, i) = g_k h_{k-i+2}.
  std::vector<std::vector<double>> varying;
  for (double g : {1.0, 2.0, 3.0}) {
    std::vector<double> h = kMarkov;
    for (double& x : h) x *= g;
    varying.push_back(h);
  }
  Eigen::MatrixXd expected(3, 3);
  expected << 1.0, 0.0, 0.0, 1.0, 2.0, 0.0, 0.75, 1.5, 3.0;
  EXPECT_TRUE(lifted_matrix_time_varying(varying, 2).isApprox(expected, 1e-15));
}

TEST(LiftedSystem, MaskingMatrixHoldsNOnesThenZeros) {
  const Eigen::MatrixXd H = masking_matrix(5, 3);
  Eigen::VectorXd expected(5);
  expected << 1, 1, 1, 0, 0;
  EXPECT_EQ(H.diagonal(), expected);
  EXPECT_EQ((H - Eigen::MatrixXd(H.diagonal().asDiagonal())).norm(), 0.0);
  EXPECT_EQ(masking_matrix(4, 0).norm(), 0.0);
  EXPECT_TRUE(masking_matrix(4, 4).isIdentity());
  // Idempotent: masking twice is masking once.
  EXPECT_EQ(H * H, H);
}

TEST(LiftedSystem, BadArgumentsAreRejectedByName) {
  EXPECT_THROW(lifted_matrix(kMarkov, 2, 5), std::invalid_argument);  // needs 7 values
  EXPECT_THROW(lifted_matrix(kMarkov, -1, 3), std::invalid_argument);
  EXPECT_THROW(lifted_matrix(kMarkov, 2, 0), std::invalid_argument);
  EXPECT_THROW(masking_matrix(4, 5), std::invalid_argument);
  try {
    lifted_matrix(kMarkov, -1, 3);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("phase_lead"), std::string::npos);
  }
}

}  // namespace
}  // namespace fesctl::ilc
