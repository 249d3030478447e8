#include "fesctl/ilc/error_dynamics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "fesctl/ilc/convergence.hpp"
#include "fesctl/ilc/learning_matrices.hpp"
#include "fesctl/ilc/lifted_system.hpp"
#include "fesctl/ilc/q_filter.hpp"
#include "fesctl/ilc/test_models.hpp"

namespace fesctl::ilc {
namespace {

// A random stable plant b0 q^-m (1 + b1 q^-1)/(1 - a q^-1), as Markov parameters.
std::vector<double> random_markov(std::mt19937& rng, int count, int m) {
  std::uniform_real_distribution<double> gain(0.3, 2.0), pole(-0.5, 0.97), zero(-0.9, 0.9);
  const double b0 = gain(rng), a = pole(rng), b1 = zero(rng);
  std::vector<double> h(static_cast<std::size_t>(count), 0.0);
  for (int d = m; d < count; ++d) {
    const auto i = static_cast<std::size_t>(d);
    h[i] = d == m ? b0 : (d == m + 1 ? a * b0 + b0 * b1 : a * h[i - 1]);
  }
  return h;
}

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> dist(lo, hi);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = dist(rng);
  return x;
}

TEST(ErrorDynamics, EquationFourMatchesTheLawInTheInputDomain) {
  // Second method: iterate (1) on (3) and compare e_{j+1} with (4), with the zero-phase Q.
  std::mt19937 rng(7);
  const int n = 20;
  const Eigen::MatrixXd P = lifted_matrix(random_markov(rng, n + 3, 3), 3, n);
  const Eigen::MatrixXd Q = zero_phase_q_filter(n);
  const Eigen::MatrixXd L = inversion_learning_matrix(n, 0.7, -0.02);
  const Eigen::VectorXd r = random_vector(rng, n, 0.2, 0.8), v = random_vector(rng, n, -0.1, 0.1);
  const std::vector<int> lengths{5, 12, 20, 9, 0, 17};
  std::size_t pass = 0;
  const auto rule = [&](const Eigen::VectorXd&) { return lengths[pass++ % lengths.size()]; };
  const std::vector<LearningPass> passes =
      simulate_learning(P, v, r, Q, L, random_vector(rng, n, 0.0, 1.0), 6, rule);
  for (std::size_t j = 0; j + 1 < passes.size(); ++j) {
    const Eigen::VectorXd e = r - passes[j].y;
    const Eigen::VectorXd predicted = next_mpl_error(P, Q, L, passes[j].pass_length, e, r, v);
    EXPECT_TRUE(predicted.isApprox(r - passes[j + 1].y, 1e-10)) << "pass " << j;
  }
}

TEST(ErrorDynamics, TheoremOneMonotoneDecreaseUnderGammaBelowOne) {
  // Property (Theorem 1 and (6)): Q = I and gamma <= 1 give ||e_{j+1}||_1 <= ||e_j||_1 and
  // ||H_{n_j} e_{j+1}||_1 <= gamma ||H_{n_j} e_j||_1 for every pass-length sequence,
  // reference and free response. 200 random plants, gains and sequences.
  std::mt19937 rng(2013);
  std::uniform_int_distribution<int> delay(0, 4), length(8, 30);
  std::uniform_real_distribution<double> fraction(0.05, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = length(rng), m = delay(rng);
    const Eigen::MatrixXd P = lifted_matrix(random_markov(rng, n + m, m), m, n);
    const DiagonalGainDesign design = design_diagonal_gain(P);
    if (design.monotone_lambda_max <= 0.0) continue;
    const double lambda = fraction(rng) * design.monotone_lambda_max;
    const Eigen::MatrixXd L = diagonal_learning_matrix(n, lambda);
    const double gamma = convergence_gamma(P, L);
    ASSERT_LE(gamma, 1.0 + 1e-12);
    std::uniform_int_distribution<int> pass_length(0, n);
    const Eigen::VectorXd v = random_vector(rng, n, -1, 1), r = random_vector(rng, n, -1, 1);
    const std::vector<LearningPass> passes =
        simulate_learning(P, v, r, identity_q_filter(n), L, random_vector(rng, n, -1, 1), 15,
                          [&](const Eigen::VectorXd&) { return pass_length(rng); });
    for (std::size_t j = 0; j + 1 < passes.size(); ++j) {
      EXPECT_LE(passes[j + 1].error_l1_mpl, passes[j].error_l1_mpl * (1 + 1e-12) + 1e-14)
          << "trial " << trial << " pass " << j;
      const int nj = passes[j].pass_length;
      const double before = (r - passes[j].y).head(nj).lpNorm<1>();
      const double after = (r - passes[j + 1].y).head(nj).lpNorm<1>();
      EXPECT_LE(after, gamma * before * (1 + 1e-12) + 1e-14) << "(6), trial " << trial;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(ErrorDynamics, GammaAboveOneAllowsAnIncreaseSoTheCriterionIsSharp) {
  // Theorem 1 is "iff": for lambda beyond monotone_lambda_max, the error e_j = unit vector
  // at the worst column of I - P L grows in one full pass: ||e_{j+1}||_1 = gamma > 1.
  const int n = 40;
  const Eigen::MatrixXd P = lifted_matrix(test::seed_model_markov(n + 10), 10, n);
  const double lambda = design_diagonal_gain(P).monotone_lambda_max * 1.05;
  const Eigen::MatrixXd L = diagonal_learning_matrix(n, lambda);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd M = -P * L;
  M.diagonal().array() += 1.0;
  Eigen::Index worst = 0;
  M.cwiseAbs().colwise().sum().maxCoeff(&worst);
  const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, worst);
  const Eigen::VectorXd next = next_mpl_error(P, identity_q_filter(n), L, n, e, zero, zero);
  EXPECT_NEAR(next.lpNorm<1>(), convergence_gamma(P, L), 1e-12);
  EXPECT_GT(next.lpNorm<1>(), 1.0);
}

TEST(ErrorDynamics, AbortedPassLearnsOnlyOnItsMeasuredPart) {
  // Bild 2: a pass cut at n_1 = 30 changes u only where L H_30 e reaches (L diagonal,
  // Q = I): samples 31..40 of the profile stay as they were.
  const int n = 40;
  const Eigen::MatrixXd P = lifted_matrix(test::seed_model_markov(n + 10), 10, n);
  const Eigen::VectorXd r = Eigen::VectorXd::Constant(n, 0.6);
  const Eigen::VectorXd u1 = Eigen::VectorXd::Constant(n, 0.1);
  const std::vector<LearningPass> passes =
      simulate_learning(P, Eigen::VectorXd::Zero(n), r, identity_q_filter(n),
                        diagonal_learning_matrix(n, 0.6), u1, 2,
                        [](const Eigen::VectorXd&) { return 30; });
  EXPECT_TRUE(passes[1].u.tail(10).isApprox(u1.tail(10)));
  EXPECT_GT(passes[1].u.head(30).minCoeff(), 0.1);
  EXPECT_LT(passes[1].error_l1_mpl, passes[0].error_l1_mpl);
}

TEST(ErrorDynamics, AbortRuleCountsTheTouchingSample) {
  Eigen::VectorXd c(4), y(4);
  c << 0.0, 0.1, 0.2, 0.3;
  y << 0.5, 0.5, 0.1, 0.5;
  EXPECT_EQ(abort_below_curve(c)(y), 3);
  y(2) = 0.25;
  EXPECT_EQ(abort_below_curve(c)(y), 4);
  EXPECT_THROW(abort_below_curve(c)(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(ErrorDynamics, SimulationClipsTheInputWhenAsked) {
  const int n = 10;
  const Eigen::MatrixXd P = lifted_matrix(test::seed_model_markov(n + 10), 10, n);
  LearningSimulationOptions clip;
  clip.clip_input = true;
  const std::vector<LearningPass> passes = simulate_learning(
      P, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Constant(n, 5.0), identity_q_filter(n),
      diagonal_learning_matrix(n, 1.0), Eigen::VectorXd::Zero(n), 3,
      [n](const Eigen::VectorXd&) { return n; }, clip);
  EXPECT_LE(passes[2].u.maxCoeff(), 1.0);
  EXPECT_GE(passes[2].u.minCoeff(), 0.0);
}

}  // namespace
}  // namespace fesctl::ilc
