#include "fesctl/ident/rls.hpp"

#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "fesctl/ident/synthetic.hpp"

namespace fesctl::ident {
namespace {

TEST(Rls, ScalarStepsMatchThesisEquationsByHand) {
  // Thesis (6.7)-(6.9) with b(0) = 0, P(0) = 10, lambda = 0.98, x = u - u_lower:
  // step 1: x = 2, y = 3: K = 10*2/(0.98 + 4*10) = 0.488043, b = 1.464129,
  //         P = (1 - 0.488043*2) * 10 / 0.98 = 0.244021.
  // step 2: x = 1, y = 1: K = 0.244021/(0.98 + 0.244021) = 0.199360,
  //         b = 1.464129 + 0.199360 (1 - 1.464129) = 1.371600.
  RlsOptions o;
  o.initial_covariance = 10.0;
  o.forgetting_factor = 0.98;
  RecursiveLeastSquares rls(o);
  EXPECT_DOUBLE_EQ(rls.update(2.0, 3.0), 3.0);
  const double K1 = 20.0 / 40.98;
  EXPECT_NEAR(rls.theta(0), 3.0 * K1, 1e-14);
  const double P1 = (1.0 - 2.0 * K1) * 10.0 / 0.98;
  EXPECT_NEAR(rls.covariance(0, 0), P1, 1e-14);
  rls.update(1.0, 1.0);
  const double K2 = P1 / (0.98 + P1);
  EXPECT_NEAR(rls.theta(0), 3.0 * K1 + K2 * (1.0 - 3.0 * K1), 1e-14);
  EXPECT_NEAR(rls.theta(0), 1.371600, 1e-6);
}

TEST(Rls, WithoutForgettingEqualsBatchLeastSquares) {
  // Property: lambda = 1, P(0) = p0 I gives the regularised LS solution
  // (Phi^T Phi + I/p0)^-1 Phi^T Y exactly (up to rounding), checked with Eigen.
  const std::vector<double> e = white_noise(300, 0.1, 5);
  const std::vector<double> u = white_noise(300, 1.0, 6);
  RlsOptions o;
  o.parameters = 3;
  o.forgetting_factor = 1.0;
  o.initial_covariance = 100.0;
  RecursiveLeastSquares rls(o);
  Eigen::MatrixXd Phi(298, 3);
  Eigen::VectorXd Y(298);
  std::vector<double> y(300, 0.0);
  for (std::size_t t = 2; t < 300; ++t) {
    y[t] = 0.8 * y[t - 1] + 0.5 * u[t - 1] - 0.2 * u[t - 2] + e[t];
    const std::array<double, 3> phi{-y[t - 1], u[t - 1], u[t - 2]};
    rls.update(phi, y[t]);
    Phi.row(static_cast<Eigen::Index>(t - 2)) << phi[0], phi[1], phi[2];
    Y(static_cast<Eigen::Index>(t - 2)) = y[t];
  }
  const Eigen::MatrixXd G = Phi.transpose() * Phi + Eigen::MatrixXd::Identity(3, 3) / 100.0;
  const Eigen::VectorXd th = G.ldlt().solve(Phi.transpose() * Y);
  const Eigen::MatrixXd Pinv = G.inverse();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(rls.theta(i), th(i), 1e-9);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(rls.covariance(i, j), Pinv(i, j), 1e-9);
  }
  EXPECT_NEAR(rls.theta(0), -0.8, 0.05);
}

TEST(Rls, ForgettingTracksAGainDropWithoutAllocating) {
  // Thesis (6.6): y = b (u(k-1) - u_lower) + noise, with b halving (fatigue) mid-way.
  RlsOptions o;
  o.forgetting_factor = 0.98;
  o.initial_covariance = 1.0;
  RecursiveLeastSquares rls(o);
  const std::vector<double> noise = white_noise(600, 0.05, 9);
  const std::vector<double> x = white_noise(600, 1.0, 10);
  double skipped_eps = 1.0;
  {
    fesctl::testing::AllocationCounter counter;
    for (std::size_t k = 0; k < 600; ++k) {
      const double b = k < 300 ? 0.8 : 0.4;
      rls.update(x[k] + 2.0, b * (x[k] + 2.0) + noise[k]);
    }
    skipped_eps = rls.update(std::numeric_limits<double>::quiet_NaN(), 1.0);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_NEAR(rls.theta(0), 0.4, 0.02);
  EXPECT_EQ(rls.updates(), 600u);
  EXPECT_EQ(rls.skipped(), 1u);
  EXPECT_EQ(skipped_eps, 0.0);
}

TEST(Rls, TraceLimitStopsCovarianceWindUp) {
  RlsOptions o;
  o.parameters = 2;
  o.forgetting_factor = 0.9;
  o.initial_covariance = 1.0;
  o.max_covariance_trace = 50.0;
  RecursiveLeastSquares rls(o);
  const std::array<double, 2> zero{0.0, 0.0};
  for (int k = 0; k < 200; ++k) rls.update(zero, 0.0);  // no excitation: P grows 1/0.9 per step
  EXPECT_NEAR(rls.covariance(0, 0) + rls.covariance(1, 1), 50.0, 1e-9);
  rls.reset();
  EXPECT_DOUBLE_EQ(rls.covariance(0, 0), 1.0);
  RlsOptions bad;
  bad.forgetting_factor = 1.5;
  EXPECT_THROW(RecursiveLeastSquares{bad}, std::invalid_argument);
  bad = RlsOptions{};
  bad.initial_theta = {1.0, 2.0};
  EXPECT_THROW(RecursiveLeastSquares{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ident
