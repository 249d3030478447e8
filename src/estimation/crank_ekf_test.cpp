#include "fesctl/estimation/crank_ekf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "allocation_counter.hpp"

namespace fesctl::estimation {
namespace {

TEST(CrankEkf, ThesisParametersArePermutedIntoTheStateOrder) {
  // The thesis prints P(0) = diag(1e3 rpm^2, 1, 1e6 deg^2, 1e2 Nm^2), x(0) = [0 1 0 0],
  // Rw = diag(0.1, 0.001, 0, 0.05) in the order [omega, k_omega, phi, m]; in (5.19)'s order
  // [omega, phi, k_omega, m] the middle two swap.
  const CrankEkfParameters p1 = CrankEkfParameters::configuration1();
  EXPECT_EQ(p1.P0.diagonal(), Eigen::Vector4d(1e3, 1e6, 1.0, 1e2));
  EXPECT_EQ(p1.x0, Eigen::Vector4d(0.0, 0.0, 1.0, 0.0));
  EXPECT_EQ(p1.Rw.diagonal(), Eigen::Vector4d(0.1, 0.0, 0.001, 0.05));
  EXPECT_EQ(p1.Rv.diagonal(), Eigen::Vector3d(1.0, 10.0, 1.0));
  EXPECT_DOUBLE_EQ(CrankEkfParameters::configuration2().Rv(1, 1), 2.56);
  EXPECT_DOUBLE_EQ(p1.step_s, 0.005);
}

TEST(CrankEkf, RejectsBadParametersNamingThem) {
  CrankEkfParameters p = CrankEkfParameters::configuration1();
  p.step_s = 0.0;
  EXPECT_THROW({ try { CrankEkf f(p); } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step_s"), std::string::npos); throw; } }, std::invalid_argument);
  p = CrankEkfParameters::configuration1();
  p.Rv(1, 1) = 0.0;
  EXPECT_THROW(CrankEkf{p}, std::invalid_argument);
}

TEST(CrankEkf, FirstSerialStepMatchesHandComputation) {
  // From P(0), x(0) of configuration 1 and a serial sample omega_T* = 40 rpm,
  // m* = 2 Nm: with diagonal P and Rv each measured state is a scalar update
  //   omega^ = 1e3 / (1e3 + 1) * 40,  P^_omega = 1e3 * 1 / 1001,
  //   m^ = 1e2 / (1e2 + 1) * 2,       P^_m = 1e2 / 101;
  // phi and k_omega are untouched. The next prior phi = 6 * 0.005 * 1 * omega^.
  CrankEkf f(CrankEkfParameters::configuration1());
  f.step({.has_serial = true, .cadence_T_rpm = 40.0, .motor_moment_Nm = 2.0});
  EXPECT_NEAR(f.cadence_T_rpm(), 40000.0 / 1001.0, 1e-10);
  EXPECT_NEAR(f.motor_moment_Nm(), 200.0 / 101.0, 1e-10);
  EXPECT_NEAR(f.covariance()(0, 0), 1000.0 / 1001.0, 1e-12);
  EXPECT_NEAR(f.covariance()(3, 3), 100.0 / 101.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.angle_deg(), 0.0);
  EXPECT_DOUBLE_EQ(f.k_omega(), 1.0);
  f.step({});  // no measurement: the posterior is the prediction
  EXPECT_NEAR(f.angle_deg(), 0.03 * 40000.0 / 1001.0, 1e-12);
}

TEST(CrankEkf, EqualsAnIndependentLinearKalmanFilterWhenKOmegaIsKnown) {
  // With k_omega fixed (zero variance in P0 and Rw) the model is linear and (5.23)-(5.24)
  // must equal the textbook gain form K = P H' (H P H' + R)^-1, x += K (y - H x),
  // P = (I - K H) P, computed here with dynamic matrices.
  CrankEkfParameters p = CrankEkfParameters::configuration2();
  p.P0(2, 2) = 0.0;
  p.Rw(2, 2) = 0.0;
  p.x0(2) = 1.1;
  p.x0(1) = 10.0;
  CrankEkf f(p);
  Eigen::VectorXd x = p.x0;
  Eigen::MatrixXd P = p.P0;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  A(1, 0) = 6.0 * p.step_s * 1.1;
  for (int l = 0; l < 300; ++l) {
    const bool serial = l % 4 == 0, angle = l % 3 == 0;
    const double t = l * p.step_s;
    const CrankMeasurement y{serial, 30.0 + 5.0 * std::sin(t), 1.0 + std::cos(3.0 * t), angle,
                             10.0 + 100.0 * t};  // the angles stay below 360: no wrap
    f.step(y);
    Eigen::MatrixXd H(0, 4);
    Eigen::VectorXd z(0), hx(0);
    Eigen::MatrixXd R(0, 0);
    std::vector<int> rows;
    if (serial) rows.insert(rows.end(), {0, 2});
    if (angle) rows.push_back(1);
    const int states[3] = {0, 1, 3};
    const double values[3] = {y.cadence_T_rpm, y.angle_deg, y.motor_moment_Nm};
    H = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), 4);
    z.resize(H.rows());
    R = Eigen::MatrixXd::Zero(H.rows(), H.rows());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      H(r, states[rows[i]]) = 1.0;
      z(r) = values[rows[i]];
      R(r, r) = p.Rv(rows[i], rows[i]);
    }
    if (H.rows() > 0) {
      const Eigen::MatrixXd K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
      x += K * (z - H * x);
      P = (Eigen::MatrixXd::Identity(4, 4) - K * H) * P;
    }
    ASSERT_LT((f.estimate() - x).norm(), 1e-8 * (1.0 + x.norm())) << "step " << l;
    ASSERT_LT((f.covariance() - P).norm(), 1e-8 * (1.0 + P.norm())) << "step " << l;
    x = A * x;
    P = A * P * A.transpose() + p.Rw;
  }
}

TEST(CrankEkf, AngleInnovationWrapsAcrossZero) {
  // Prior 350 deg and a measurement at 2 deg: a 12 deg innovation, not -348 deg.
  CrankEkfParameters p = CrankEkfParameters::configuration2();
  p.x0(1) = 350.0;
  p.P0(1, 1) = p.Rv(1, 1);  // gain 1/2 for the angle
  CrankEkf f(p);
  f.step({.has_angle = true, .angle_deg = 2.0});
  EXPECT_NEAR(f.angle_deg(), 356.0, 1e-9);
}

TEST(CrankEkf, ConvergesToTheCalibrationFactorFromAbsoluteAngles) {
  // Sensed cadence 40 rpm (0.5 rpm quantised, 50 Hz), true cadence 1.1 * 40 rpm, angle
  // from an 8-bit absolute sensor at 200 Hz: k_omega must settle at 1.1.
  CrankEkf f(CrankEkfParameters::configuration2());
  const double k_true = 1.1, omega_T = 40.3;
  double max_error_late = 0.0, k_sum = 0.0, cadence_sum = 0.0;
  int late = 0;
  for (int l = 0; l < 6000; ++l) {
    const double t = l * 0.005;
    const double phi = wrap_degrees(37.0 + 6.0 * k_true * omega_T * t);
    CrankMeasurement y;
    y.has_serial = l % 4 == 0;
    y.cadence_T_rpm = 0.5 * std::round(omega_T / 0.5);
    y.motor_moment_Nm = 3.0;
    y.has_angle = true;
    y.angle_deg = 360.0 / 256.0 * std::floor(phi / (360.0 / 256.0));
    f.step(y);
    if (t > 10.0) {
      max_error_late = std::max(max_error_late, std::abs(wrap_degrees_signed(f.angle_deg() - phi)));
      k_sum += f.k_omega();
      cadence_sum += f.cadence_rpm();
      ++late;
    }
  }
  // Rw's k_omega variance (0.001 per 5 ms step) lets k^ wander quickly: compare means.
  EXPECT_NEAR(cadence_sum / late, k_true * omega_T, 0.2);
  EXPECT_NEAR(k_sum / late, k_true * omega_T / 40.5, 0.005);  // the filter sees the quantised omega_T
  EXPECT_LT(max_error_late, 3.0);
  EXPECT_NEAR(f.motor_moment_Nm(), 3.0, 0.05);
}

TEST(CrankEkf, StepAllocatesNothing) {
  CrankEkf f(CrankEkfParameters::configuration1());
  fesctl::testing::AllocationCounter counter;
  for (int l = 0; l < 100; ++l)
    f.step({l % 4 == 0, 40.0, 1.0, l % 50 == 0, 20.0});
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace fesctl::estimation
