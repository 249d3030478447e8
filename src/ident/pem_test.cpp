#include "fesctl/ident/pem.hpp"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fesctl/ident/filtering.hpp"
#include "fesctl/ident/preprocess.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/synthetic.hpp"

namespace fesctl::ident {
namespace {

std::vector<double> test_prbs(int samples, int hold, double mean, double amplitude, std::uint32_t seed) {
  PrbsOptions p;
  p.samples = samples;
  p.hold_samples = hold;
  p.mean = mean;
  p.amplitude = amplitude;
  p.seed = seed;
  return prbs(p);
}

// Flattened true free coefficients in theta order.
Eigen::VectorXd true_theta(const PolynomialModel& m, const ModelOrders& o, bool fixed_D) {
  std::vector<double> v;
  for (int i = 1; i <= o.na; ++i) v.push_back(m.A[i]);
  for (int i = 0; i <= o.nb; ++i) v.push_back(m.B[i]);
  for (int i = 1; i <= o.nc; ++i) v.push_back(m.C[i]);
  if (!fixed_D) for (int i = 1; i <= o.nd; ++i) v.push_back(m.D[i]);
  for (int i = 1; i <= o.nf; ++i) v.push_back(m.F[i]);
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::VectorXd z_scores(const Estimate& est, const Eigen::VectorXd& truth) {
  Eigen::VectorXd z(truth.size());
  for (Eigen::Index i = 0; i < truth.size(); ++i) {
    z(i) = (est.theta(i) - truth(i)) / std::sqrt(est.covariance(i, i));
  }
  return z;
}

PolynomialModel armax_truth() {
  // Second-order plant with coloured equation noise (C with a root at 0.7 and 0.2).
  PolynomialModel m;
  m.structure = ModelStructure::armax;
  m.A = Polynomial{1.0, -1.5, 0.7};
  m.B = Polynomial{1.0, 0.5};
  m.C = Polynomial{1.0, -0.9, 0.14};
  m.nk = 2;
  m.Ts_s = 0.05;
  return m;
}

TEST(Armax, RecoversPolynomialsWithinThreeSigma) {
  const PolynomialModel truth = armax_truth();
  const ModelOrders o{2, 1, 2, 0, 0, 2};
  const Dataset d = simulate_model(truth, test_prbs(4000, 3, 0.0, 1.0, 11), 0.5, 21);
  const Estimate est = armax(d, o);
  ASSERT_EQ(est.theta.size(), 6);
  const Eigen::VectorXd z = z_scores(est, true_theta(truth, o, false));
  for (Eigen::Index i = 0; i < z.size(); ++i) EXPECT_LT(std::abs(z(i)), 3.0) << est.parameter_names[static_cast<std::size_t>(i)];
  EXPECT_TRUE(est.converged);
  EXPECT_NEAR(est.model.noise_variance, 0.25, 0.25 * 0.1);
  EXPECT_LT(detail::max_root_radius(est.model.C.coefficient_vector()), 1.0);
  EXPECT_EQ(est.std_dev.C.size(), 3u);
  EXPECT_GT(est.std_dev.C[1], 0.0);
}

TEST(Armax, StandardDeviationsAreHonestAcrossSeeds) {
  // z = (theta^ - theta)/sigma^ should be ~N(0, 1): mean z^2 near 1, |z| > 3 rare.
  const PolynomialModel truth = armax_truth();
  const ModelOrders o{2, 1, 2, 0, 0, 2};
  const Eigen::VectorXd th = true_theta(truth, o, false);
  double sum_z2 = 0.0;
  int outside = 0;
  int count = 0;
  for (std::uint32_t s = 0; s < 24; ++s) {
    const Dataset d = simulate_model(truth, test_prbs(2000, 3, 0.0, 1.0, 40 + s), 0.5, 400 + s);
    const Eigen::VectorXd z = z_scores(armax(d, o), th);
    sum_z2 += z.squaredNorm();
    for (Eigen::Index i = 0; i < z.size(); ++i) outside += std::abs(z(i)) > 3.0 ? 1 : 0;
    count += static_cast<int>(z.size());
  }
  // 144 values: the mean of z^2 has std ~ sqrt(2/144) = 0.12.
  EXPECT_NEAR(sum_z2 / count, 1.0, 0.4);
  EXPECT_LE(outside, 3);
}

TEST(OutputError, RecoversPlantUnderColouredNoise) {
  PolynomialModel truth;
  truth.structure = ModelStructure::oe;
  truth.B = Polynomial{0.3217};  // thesis (5.34): 0.3217 q^-3 / (1 - 0.4576 q^-1)
  truth.F = Polynomial{1.0, -0.4576};
  truth.nk = 3;
  truth.Ts_s = 0.02;
  const ModelOrders o{0, 0, 0, 0, 1, 3};
  // OE with white output noise is the true structure: z-scores are N(0, 1).
  const Dataset d = simulate_model(truth, test_prbs(3000, 2, 40.0, 10.0, 5), 0.3, 6);
  const Estimate est = oe(detrend(d, Detrend::mean).data, o);
  const Eigen::VectorXd z = z_scores(est, true_theta(truth, o, false));
  for (Eigen::Index i = 0; i < z.size(); ++i) EXPECT_LT(std::abs(z(i)), 3.0);
  EXPECT_NEAR(est.model.plant().dc_gain(), 0.3217 / (1 - 0.4576), 0.02);
  EXPECT_TRUE(est.converged) << est.termination_detail;
  EXPECT_EQ(est.termination, Termination::converged);
}

TEST(OutputError, IntegratingPlantIsReportedAtTheStabilityBoundNotConverged) {
  // y = 0.05 q^-1 / (1 - q^-1) u: the true F root is z = 1, outside the model set
  // |z| <= 0.999 that the projection enforces. The optimiser can only hold the pole at the
  // bound; that is a constrained stop, not a minimum, and must not be called converged.
  PolynomialModel truth;
  truth.structure = ModelStructure::oe;
  truth.B = Polynomial{0.05};
  truth.F = Polynomial{1.0, -1.0};
  truth.nk = 1;
  truth.Ts_s = 0.05;
  const Dataset d = simulate_model(truth, test_prbs(2000, 20, 0.0, 1.0, 7), 0.2, 8);
  const Estimate est = oe(detrend(d, Detrend::linear).data, ModelOrders{0, 0, 0, 0, 1, 1});
  EXPECT_FALSE(est.converged);
  EXPECT_EQ(est.termination, Termination::at_bound) << est.termination_detail;
  EXPECT_THAT(est.termination_detail, ::testing::HasSubstr("root of F"));
}

TEST(OutputError, IterationLimitIsNotConvergence) {
  PolynomialModel truth;
  truth.structure = ModelStructure::oe;
  truth.B = Polynomial{0.3217};
  truth.F = Polynomial{1.0, -0.4576};
  truth.nk = 3;
  truth.Ts_s = 0.02;
  const Dataset d = simulate_model(truth, test_prbs(3000, 2, 0.0, 10.0, 5), 0.3, 6);
  PolynomialModel start = truth;
  start.B = Polynomial{0.05};
  start.F = Polynomial{1.0, 0.3};
  PemOptions opt;
  opt.max_iterations = 1;
  const Estimate est = refine(d, start, opt);
  EXPECT_FALSE(est.converged);
  EXPECT_EQ(est.termination, Termination::iteration_limit) << est.termination_detail;
  EXPECT_EQ(est.iterations, 1);
}

TEST(BoxJenkins, FixedRippleAndDriftPolynomialAsInSchauer2002) {
  // Schauer et al. 2002 Table 2 model M1: H_p = 0.0035 q^-3 / (1 - 0.985 q^-1), Ts = 50 ms,
  // pulse width in us, cadence in rpm. Disturbance: cadence ripple at the crank frequency
  // f_d (50 rpm -> 5.236 rad/s), a linear fatigue drift, and C/D e with the known
  // D = (1 - q^-1)(1 - 2 cos(f_d Ts) q^-1 + q^-2) of eq. (2).
  const double Ts = 0.05;
  const double fd = 50.0 / 60.0 * 2.0 * std::numbers::pi;
  const Polynomial Ds{1.0, -2.0 * std::cos(fd * Ts), 1.0};
  const Polynomial D = Polynomial{1.0, -1.0} * Ds;
  PolynomialModel truth;
  truth.structure = ModelStructure::bj;
  truth.B = Polynomial{0.0035};
  truth.F = Polynomial{1.0, -0.985};
  truth.C = Polynomial{1.0, -0.6};
  truth.D = D;
  truth.nk = 3;
  truth.Ts_s = Ts;
  const int N = 4000;
  // The rider cycles at the operating point (300 us, 45 + 70 rpm) before the PRBS starts:
  // the deviations from it are simulated from rest.
  const std::vector<double> u = test_prbs(N, 50, 300.0, 60.0, 3);
  std::vector<double> du(u);
  for (double& v : du) v -= 300.0;
  const Dataset deviation = simulate_model(truth, du, 0.05, 8);
  std::vector<double> y = deviation.y();
  for (int k = 0; k < N; ++k) {
    y[static_cast<std::size_t>(k)] +=
        45.0 + 0.0035 / 0.015 * 300.0 + 2.0 * std::sin(fd * Ts * k + 0.4) - 0.02 * Ts * k;
  }
  const Dataset d = detrend(Dataset(u, y, Ts), Detrend::linear).data;
  PemOptions opt;
  opt.fixed_D = D;
  const ModelOrders o{0, 0, 1, 0, 1, 3};
  const Estimate est = bj(d, o, opt);
  ASSERT_EQ(est.theta.size(), 3);  // b0, c1, f1
  const Eigen::VectorXd z = z_scores(est, true_theta(truth, o, true));
  for (Eigen::Index i = 0; i < z.size(); ++i) EXPECT_LT(std::abs(z(i)), 3.0) << est.parameter_names[static_cast<std::size_t>(i)];
  EXPECT_TRUE(approx_equal(est.model.D, D, 1e-12));
  EXPECT_EQ(est.std_dev.D, std::vector<double>(4, 0.0));
  EXPECT_NEAR(est.model.plant().dc_gain(), 0.0035 / 0.015, 0.02);
}

TEST(BoxJenkins, EstimatedNoiseModelWithinThreeSigma) {
  // BJ with its noise denominator estimated too: plant and noise dynamics differ.
  PolynomialModel truth;
  truth.structure = ModelStructure::bj;
  truth.B = Polynomial{0.5, 0.3};
  truth.F = Polynomial{1.0, -0.8};
  truth.C = Polynomial{1.0, 0.4};
  truth.D = Polynomial{1.0, -0.9};
  truth.nk = 1;
  truth.Ts_s = 0.05;
  const ModelOrders o{0, 1, 1, 1, 1, 1};
  const Dataset d = simulate_model(truth, test_prbs(4000, 2, 0.0, 1.0, 13), 0.3, 14);
  const Estimate est = bj(d, o);
  ASSERT_EQ(est.parameter_names, (std::vector<std::string>{"b0", "b1", "c1", "d1", "f1"}));
  const Eigen::VectorXd z = z_scores(est, true_theta(truth, o, false));
  for (Eigen::Index i = 0; i < z.size(); ++i) EXPECT_LT(std::abs(z(i)), 3.0) << est.parameter_names[static_cast<std::size_t>(i)];
}

TEST(Pem, RefineProjectsAnUnstableStartIntoTheDisc) {
  const PolynomialModel truth = armax_truth();
  const Dataset d = simulate_model(truth, test_prbs(1500, 3, 0.0, 1.0, 2), 0.5, 3);
  PolynomialModel start = truth;
  start.C = Polynomial{1.0, -2.5, 1.5};  // roots 1.5 and 1: outside / on the circle
  const Estimate est = refine(d, start);
  EXPECT_LT(detail::max_root_radius(est.model.C.coefficient_vector()), 1.0);
  EXPECT_NEAR(est.model.C[1], -0.9, 0.15);
}

TEST(Pem, OptionErrorsNameTheField) {
  const Dataset d = simulate_model(armax_truth(), test_prbs(500, 3, 0.0, 1.0, 2), 0.5, 3);
  PemOptions opt;
  opt.stability_radius = 1.2;
  EXPECT_THAT([&] { armax(d, ModelOrders{2, 1, 2, 0, 0, 2}, opt); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("stability_radius")));
  PemOptions fixed;
  fixed.fixed_D = Polynomial{1.0, -1.0};
  EXPECT_THROW(oe(d, ModelOrders{0, 1, 0, 0, 1, 2}, fixed), std::invalid_argument);
  EXPECT_THROW(bj(d, ModelOrders{0, 1, 1, 2, 1, 2}, fixed), std::invalid_argument);
  EXPECT_THROW(armax(d, ModelOrders{2, 1, 2, 0, 1, 2}), std::invalid_argument);
  EXPECT_THAT([&] { armax(d.slice(0, 30), ModelOrders{2, 1, 2, 0, 0, 2}); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("too few")));
}

}  // namespace
}  // namespace fesctl::ident
