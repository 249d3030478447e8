#include "fesctl/ident/arx.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fesctl/ident/dataset_csv.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/synthetic.hpp"

namespace fesctl::ident {
namespace {

// Deterministic record reproducible in numpy (see the golden test below).
Dataset golden_record() {
  const int N = 80;
  std::vector<double> u(N), e(N), y(N, 0.0);
  for (int k = 0; k < N; ++k) {
    const double kd = k;
    u[static_cast<std::size_t>(k)] = std::cos(0.7 * kd) + (std::sin(0.05 * kd * kd) > 0 ? 1.0 : -1.0);
    e[static_cast<std::size_t>(k)] = 0.1 * std::sin(12.9898 * kd + 0.5) * std::cos(78.233 * kd);
  }
  for (std::size_t t = 0; t < static_cast<std::size_t>(N); ++t) {
    y[t] = e[t];
    if (t >= 1) y[t] += 1.5 * y[t - 1] + u[t - 1];
    if (t >= 2) y[t] += -0.7 * y[t - 2] + 0.5 * u[t - 2];
  }
  return Dataset(u, y, 0.1);
}

TEST(Arx, MatchesNumpyLeastSquaresOnTheSameRecord) {
  // Golden values: /usr/bin/python3 with numpy, same u, e, y formulas as golden_record();
  // Phi rows t = 2..79 = [-y(t-1), -y(t-2), u(t-1), u(t-2)], np.linalg.lstsq(Phi, Y),
  // s2 = |r|^2 / (78 - 4), std = sqrt(diag(s2 inv(Phi^T Phi))).
  ModelOrders o;
  o.na = 2;
  o.nb = 1;
  o.nk = 1;
  const Estimate est = arx(golden_record(), o);
  const std::vector<double> theta{-1.502692177451459, 0.702449163445115, 1.007300137884532, 0.487886883663364};
  const std::vector<double> sd{0.002357813320936, 0.002380894553161, 0.005044119974557, 0.006163985603669};
  ASSERT_EQ(est.theta.size(), 4);
  for (Eigen::Index i = 0; i < 4; ++i) {
    EXPECT_NEAR(est.theta(i), theta[static_cast<std::size_t>(i)], 1e-11);
    EXPECT_NEAR(std::sqrt(est.covariance(i, i)), sd[static_cast<std::size_t>(i)], 1e-12);
  }
  EXPECT_NEAR(est.model.noise_variance, 0.0024786720155889046, 1e-14);
  EXPECT_DOUBLE_EQ(est.model.A[0], 1.0);
  EXPECT_DOUBLE_EQ(est.model.A[1], est.theta(0));
  EXPECT_DOUBLE_EQ(est.model.B[1], est.theta(3));
  EXPECT_DOUBLE_EQ(est.std_dev.A[0], 0.0);
  EXPECT_NEAR(est.std_dev.B[0], sd[2], 1e-12);
  EXPECT_EQ(est.parameter_names, (std::vector<std::string>{"a1", "a2", "b0", "b1"}));
  EXPECT_EQ(est.samples_used, 78u);
}

TEST(Arx, NoiseFreeDataGiveTheExactModelWithDelay) {
  // Schauer et al. 2000 (14): y = 0.0005534 q^-2 / (1 - 1.21 q^-1 + 0.41 q^-2) u, Ts = 0.1 s.
  PolynomialModel truth;
  truth.A = Polynomial{1.0, -1.21, 0.41};
  truth.B = Polynomial{0.0005534};
  truth.nk = 2;
  truth.Ts_s = 0.1;
  PrbsOptions p;
  p.samples = 400;
  p.hold_samples = 3;
  p.mean = 250;
  p.amplitude = 100;
  const Dataset d = simulate_model(truth, prbs(p), 0.0, 1);
  ModelOrders o;
  o.na = 2;
  o.nb = 0;
  o.nk = 2;
  const Estimate est = arx(d, o);
  EXPECT_NEAR(est.model.A[1], -1.21, 1e-9);
  EXPECT_NEAR(est.model.A[2], 0.41, 1e-9);
  EXPECT_NEAR(est.model.B[0], 0.0005534, 1e-12);
  EXPECT_NEAR(est.fit_percent, 100.0, 1e-4);
}

TEST(Arx, RecoversTruthWithinThreeSigmaAndSigmaIsHonest) {
  // ARX truth with white equation noise: the LS estimate is unbiased and its covariance
  // exact, so z = (theta^ - theta) / sigma^ ~ N(0, 1) over seeds.
  PolynomialModel truth;
  truth.A = Polynomial{1.0, -1.5, 0.7};
  truth.B = Polynomial{1.0, 0.5};
  truth.nk = 1;
  truth.Ts_s = 0.05;
  const std::vector<double> th{-1.5, 0.7, 1.0, 0.5};
  ModelOrders o{2, 1, 0, 0, 0, 1};
  PrbsOptions p;
  p.samples = 1000;
  p.hold_samples = 2;
  double sum_z2 = 0.0;
  int outside = 0;
  const int seeds = 40;
  for (int s = 0; s < seeds; ++s) {
    p.seed = static_cast<std::uint32_t>(3 + s);
    const Estimate est = arx(simulate_model(truth, prbs(p), 0.3, static_cast<std::uint32_t>(100 + s)), o);
    for (Eigen::Index i = 0; i < 4; ++i) {
      const double z = (est.theta(i) - th[static_cast<std::size_t>(i)]) / std::sqrt(est.covariance(i, i));
      sum_z2 += z * z;
      if (std::abs(z) > 3.0) ++outside;
    }
  }
  // 160 z values: mean z^2 has std sqrt(2/160) = 0.11; P(|z| > 3) = 0.27 %.
  EXPECT_NEAR(sum_z2 / (4 * seeds), 1.0, 0.35);
  EXPECT_LE(outside, 2);
}

TEST(Arx, ErrorsForShortDataAndNoExcitation) {
  ModelOrders o{2, 1, 0, 0, 0, 1};
  EXPECT_THAT([&] { arx(Dataset(std::vector<double>(15, 1.0), std::vector<double>(15, 0.5), 0.1), o); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("15 samples are too few")));
  std::vector<double> u(200, 1.0), y(200);
  for (std::size_t k = 0; k < 200; ++k) y[k] = std::sin(0.1 * static_cast<double>(k));
  EXPECT_THAT([&] { arx(Dataset(u, y, 0.1, {"pw", "us"}), ModelOrders{2, 1, 0, 0, 0, 1}); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("'pw' is not persistently exciting")));
  EXPECT_THROW(arx(Dataset(u, y, 0.1), ModelOrders{1, 0, 1, 0, 0, 1}), std::invalid_argument);
}

// Second method: the one-pass normal equations (Cholesky) against column-pivoting QR of Phi.
// Both solve the same least-squares problem; they differ by the rounding of the normal
// equations, about cond(scaled Gram) * eps relative in norm (statistically nothing: the
// standard deviations are ~1e-3 relative).
void expect_same_estimate(const Estimate& fast, const Estimate& qr, double rel) {
  ASSERT_EQ(fast.theta.size(), qr.theta.size());
  EXPECT_LE((fast.theta - qr.theta).norm(), rel * qr.theta.norm())
      << (fast.theta - qr.theta).norm() / qr.theta.norm();
  EXPECT_LE((fast.covariance - qr.covariance).norm(), rel * qr.covariance.norm());
  EXPECT_NEAR(fast.loss, qr.loss, rel * qr.loss);
  EXPECT_NEAR(fast.fit_percent, qr.fit_percent, 1e-8);
  EXPECT_EQ(fast.samples_used, qr.samples_used);
}

// The DaISy hair-dryer record (1000 samples, u and y with their offsets, so the Gram matrix
// is far from diagonal); FESCTL_DRYER_CSV overrides the path.
TEST(Arx, NormalEquationsEqualQrOnTheHairDryer) {
  const char* env = std::getenv("FESCTL_DRYER_CSV");
  const std::string path = env != nullptr ? env : "/work/shared/data/daisy-dryer/dryer.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no hair-dryer record at " << path;
  const Dataset d = read_csv(path, CsvColumns{});
  ASSERT_EQ(d.size(), 1000u);
  for (const ModelOrders& o :
       {ModelOrders{2, 1, 0, 0, 0, 3}, ModelOrders{4, 3, 0, 0, 0, 2}, ModelOrders{1, 0, 0, 0, 0, 1}}) {
    SCOPED_TRACE(o.na);
    expect_same_estimate(arx(d, o), arx(d, o, ArxSolver::qr), 1e-10);
  }
}

// Synthetic: the 4000-sample ARMAX record of the compare benchmark (coloured noise, PRBS).
TEST(Arx, NormalEquationsEqualQrOnSyntheticArmaxData) {
  PolynomialModel truth;
  truth.structure = ModelStructure::armax;
  truth.A = Polynomial{1.0, -1.5, 0.7};
  truth.B = Polynomial{1.0, 0.5};
  truth.C = Polynomial{1.0, -0.9, 0.14};
  truth.nk = 2;
  truth.Ts_s = 0.05;
  PrbsOptions p;
  p.samples = 4000;
  p.hold_samples = 3;
  p.seed = 11;
  const Dataset d = simulate_model(truth, prbs(p), 0.5, 21);
  expect_same_estimate(arx(d, ModelOrders{2, 1, 0, 0, 0, 2}),
                       arx(d, ModelOrders{2, 1, 0, 0, 0, 2}, ArxSolver::qr), 1e-10);
}

// An input that barely moves (1 + 1e-6 PRBS): u(t-1) and u(t-2) are nearly collinear, the
// scaled Gram matrix has reciprocal condition far below 1e-7, and arx falls back to QR,
// giving QR's numbers exactly.
TEST(Arx, IllConditionedRegressionFallsBackToQr) {
  PrbsOptions p;
  p.samples = 600;
  p.seed = 5;
  std::vector<double> u = prbs(p);
  for (double& v : u) v = 1.0 + 1e-6 * v;
  std::vector<double> y(u.size(), 0.0);
  for (std::size_t t = 2; t < u.size(); ++t)
    y[t] = 0.6 * y[t - 1] + u[t - 1] + 0.3 * u[t - 2] + 1e-9 * std::sin(1.7 * static_cast<double>(t));
  const Dataset d(u, y, 0.1);
  const ModelOrders o{1, 1, 0, 0, 0, 1};
  const Estimate fast = arx(d, o);
  const Estimate qr = arx(d, o, ArxSolver::qr);
  for (Eigen::Index i = 0; i < qr.theta.size(); ++i) EXPECT_EQ(fast.theta[i], qr.theta[i]) << i;
  EXPECT_EQ(fast.loss, qr.loss);
}

}  // namespace
}  // namespace fesctl::ident
