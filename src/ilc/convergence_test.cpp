#include "fesctl/ilc/convergence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "fesctl/ilc/learning_matrices.hpp"
#include "fesctl/ilc/lifted_system.hpp"
#include "fesctl/ilc/test_models.hpp"

namespace fesctl::ilc {
namespace {

Eigen::MatrixXd two_by_two() {
  Eigen::MatrixXd P(2, 2);
  P << 1.0, 0.0, 0.5, 1.0;
  return P;
}

TEST(Convergence, GammaOfAHandComputedCase) {
  // Hand: P = [1 0; 0.5 1], L = 0.8 I: I - P L = [0.2 0; -0.4 0.2], column sums 0.6 and
  // 0.2, so gamma = 0.6; its singular values are 0.2 (sqrt(2) +- 1), the largest 0.482843.
  const Eigen::MatrixXd L = diagonal_learning_matrix(2, 0.8);
  EXPECT_NEAR(convergence_gamma(two_by_two(), L), 0.6, 1e-15);
  EXPECT_NEAR(convergence_gamma_2norm(two_by_two(), L), 0.2 * (std::numbers::sqrt2 + 1.0), 1e-14);
}

TEST(Convergence, DiagonalDesignOfTheHandCase) {
  // Hand: gamma(lambda) = |1 - lambda| + lambda/2, minimal 0.5 at lambda = 1, and
  // gamma = 1 again at 1.5 lambda - 1 = 1, lambda = 4/3.
  const DiagonalGainDesign d = design_diagonal_gain(two_by_two());
  EXPECT_NEAR(d.best_lambda, 1.0, 1e-8);
  EXPECT_NEAR(d.best_gamma, 0.5, 1e-8);
  EXPECT_NEAR(d.monotone_lambda_max, 4.0 / 3.0, 1e-8);
}

TEST(Convergence, SeedModelReproducesBild6) {
  // Hand, (5) for L = lambda I and the Toeplitz P of (7): the first column dominates, so
  //   gamma(lambda) = |1 - p1 lambda| + lambda S,  S = sum_{i>=2} p_i
  //                 = |1 - 1.0494 lambda| + lambda c (1 - 0.9816^(n-1))/(1 - 0.9816)
  // with c = 0.9816 * 1.0494 - 1.0174: best lambda = 1/1.0494, best gamma = S/1.0494,
  // gamma <= 1 up to 2/(1.0494 + S). Octave (norm(eye(n) - lambda P, 1) on a 0.001 grid)
  // gives the same: n = 50: 0.953 / 0.392806 / 1.368; n = 40: 0.953 / 0.338810 / 1.423.
  for (int n : {40, 50}) {
    const double c = 0.9816 * 1.0494 - 1.0174;
    const double S = c * (1.0 - std::pow(0.9816, n - 1)) / (1.0 - 0.9816);
    const Eigen::MatrixXd P = lifted_matrix(test::seed_model_markov(n + 10), 10, n);
    const DiagonalGainDesign d = design_diagonal_gain(P);
    EXPECT_NEAR(d.best_lambda, 1.0 / 1.0494, 1e-7) << n;
    EXPECT_NEAR(d.best_gamma, S / 1.0494, 1e-8) << n;
    EXPECT_NEAR(d.monotone_lambda_max, 2.0 / (1.0494 + S), 1e-8) << n;
  }
  // The published figure (n = 50 samples, the 1 s maximum of §2): monotone for
  // lambda in [0, 1.35] (caption: < 1.3), fastest at lambda ~ 0.95 with gamma ~ 0.4.
  const Eigen::MatrixXd P50 = lifted_matrix(test::seed_model_markov(60), 10, 50);
  const DiagonalGainDesign d50 = design_diagonal_gain(P50);
  EXPECT_NEAR(d50.best_lambda, 0.95, 0.01);
  EXPECT_NEAR(d50.best_gamma, 0.4, 0.01);
  EXPECT_NEAR(d50.monotone_lambda_max, 1.35, 0.02);
}

TEST(Convergence, SweepAgreesWithOctaveAndWithTheDesign) {
  // Octave: norm(eye(n) - 0.6 P, 1) = 0.583623 (n = 40), 0.617618 (n = 50);
  // norm(eye(n) - 0.6 P, 2) = 0.374203.
  const Eigen::MatrixXd P40 = lifted_matrix(test::seed_model_markov(50), 10, 40);
  const Eigen::MatrixXd P50 = lifted_matrix(test::seed_model_markov(60), 10, 50);
  const LambdaSweep s40 = sweep_diagonal_gain(P40, {0.0, 0.6});
  EXPECT_NEAR(s40.gamma[0], 1.0, 1e-15);
  EXPECT_NEAR(s40.gamma[1], 0.583623, 1e-6);
  EXPECT_NEAR(s40.gamma_2norm[1], 0.374203, 1e-6);
  EXPECT_NEAR(sweep_diagonal_gain(P50, {0.6}).gamma[0], 0.617618, 1e-6);
  const std::vector<double> grid = lambda_grid(0.0, 2.0, 0.02);
  ASSERT_EQ(grid.size(), 101u);
  EXPECT_NEAR(grid.back(), 2.0, 1e-12);
  const LambdaSweep sweep = sweep_diagonal_gain(P50, grid);
  const DiagonalGainDesign d = design_diagonal_gain(P50);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_GE(sweep.gamma[i], d.best_gamma - 1e-12);
    EXPECT_EQ(sweep.gamma[i] <= 1.0, grid[i] <= d.monotone_lambda_max) << grid[i];
  }
}

TEST(Convergence, PhaseLeadBelowTheRelativeDegreeNeverConvergesMonotonically) {
  // phi = 9: diag(P) = 0, so I - lambda P keeps its unit diagonal and gamma >= 1.
  const Eigen::MatrixXd P = lifted_matrix(test::seed_model_markov(60), 9, 40);
  const DiagonalGainDesign d = design_diagonal_gain(P);
  EXPECT_EQ(d.monotone_lambda_max, 0.0);
  EXPECT_GE(convergence_gamma(P, diagonal_learning_matrix(40, 0.5)), 1.0);
}

TEST(Convergence, InversionBasedDesignOfTheSeedModel) {
  // §4/Bild 6: L_inv(0.9, -0.01) predicts at least 80 % reduction per pass (gamma <= 0.2).
  // Octave (grid l1 = 0.5:0.01:1.3, l2 = -0.05:0.0005:0.02, n = 50): best l1 = 0.95,
  // l2 = -0.011, gamma = 0.037121; gamma(0.9, -0.01) = 0.090018.
  const int n = 50;
  const Eigen::MatrixXd P = lifted_matrix(test::seed_model_markov(n + 10), 10, n);
  EXPECT_NEAR(convergence_gamma(P, inversion_learning_matrix(n, 0.9, -0.01)), 0.090018, 1e-6);
  // The same grid steps around the optimum (keeps the test fast under sanitizers).
  std::vector<double> l1s, l2s;
  for (int i = 0; i <= 10; ++i) l1s.push_back(0.9 + 0.01 * i);
  for (int i = 0; i <= 20; ++i) l2s.push_back(-0.015 + 0.0005 * i);
  const InversionGainDesign d = design_inversion_gain(P, l1s, l2s);
  EXPECT_NEAR(d.l1, 0.95, 1e-9);
  EXPECT_NEAR(d.l2, -0.011, 1e-9);
  EXPECT_NEAR(d.gamma, 0.037121, 1e-6);
  // P^-1 itself: gamma = 0.
  EXPECT_NEAR(convergence_gamma(P, model_inverse(P)), 0.0, 1e-12);
}

TEST(Convergence, BadInputIsRejected) {
  EXPECT_THROW(convergence_gamma(two_by_two(), Eigen::MatrixXd::Identity(3, 3)),
               std::invalid_argument);
  EXPECT_THROW(design_diagonal_gain(Eigen::MatrixXd(2, 3)), std::invalid_argument);
  EXPECT_THROW(lambda_grid(1.0, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(lambda_grid(0.0, 1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ilc
