#include "fesctl/estimation/crank_ekf.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fesctl::estimation {

namespace {

constexpr double kDegPerSecondPerRpm = 6.0;  // 360 deg / 60 s

bool symmetric_positive_semidefinite(const Eigen::Ref<const Eigen::MatrixXd>& m, bool strictly) {
  if (!m.allFinite() || !m.isApprox(m.transpose(), 1e-12)) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
  return strictly ? eig.eigenvalues().minCoeff() > 0.0 : eig.eigenvalues().minCoeff() >= 0.0;
}

CrankEkfParameters thesis_parameters(double angle_variance_deg2) {
  CrankEkfParameters p;
  p.step_s = 0.005;
  p.Rv = Eigen::Vector3d(1.0, angle_variance_deg2, 1.0).asDiagonal();
  // Printed order [omega, k_omega, phi, m]: Rw = diag(0.1, 0.001, 0, 0.05),
  // P(0) = diag(1e3, 1, 1e6, 1e2), x(0) = [0 1 0 0]; permuted into (5.19).
  p.Rw = Eigen::Vector4d(0.1, 0.0, 0.001, 0.05).asDiagonal();
  p.P0 = Eigen::Vector4d(1e3, 1e6, 1.0, 1e2).asDiagonal();
  p.x0 << 0.0, 0.0, 1.0, 0.0;
  return p;
}

}  // namespace

double wrap_degrees(double angle_deg) noexcept {
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0.0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

double wrap_degrees_signed(double angle_deg) noexcept {
  const double a = wrap_degrees(angle_deg);
  return a > 180.0 ? a - 360.0 : a;
}

CrankEkfParameters CrankEkfParameters::configuration1() { return thesis_parameters(10.0); }
CrankEkfParameters CrankEkfParameters::configuration2() { return thesis_parameters(1.6 * 1.6); }

void CrankEkfParameters::validate() const {
  if (!(step_s > 0.0) || !std::isfinite(step_s))
    throw std::invalid_argument("crank EKF: step_s = " + std::to_string(step_s) + " must be > 0");
  if (!symmetric_positive_semidefinite(Rv, true))
    throw std::invalid_argument("crank EKF: Rv must be symmetric positive definite");
  if (!symmetric_positive_semidefinite(Rw, false))
    throw std::invalid_argument("crank EKF: Rw must be symmetric positive semidefinite");
  if (!symmetric_positive_semidefinite(P0, false))
    throw std::invalid_argument("crank EKF: P0 must be symmetric positive semidefinite");
  if (!x0.allFinite()) throw std::invalid_argument("crank EKF: x0 must be finite");
}

CrankEkf::CrankEkf(const CrankEkfParameters& parameters) : p_((parameters.validate(), parameters)) { reset(); }

void CrankEkf::reset() noexcept {
  prior_ = p_.x0;
  prior_(1) = wrap_degrees(prior_(1));
  prior_P_ = p_.P0;
  posterior_ = prior_;
  posterior_P_ = prior_P_;
}

double CrankEkf::angle_rad() const noexcept { return posterior_(1) * std::numbers::pi / 180.0; }

void CrankEkf::step(const CrankMeasurement& y) noexcept {
  // H(l) of (5.21): rows select omega_T, phi and m_M when their flag is set.
  const double d1 = y.has_serial ? 1.0 : 0.0;
  const double d2 = y.has_angle ? 1.0 : 0.0;
  Eigen::Matrix<double, 3, 4> H = Eigen::Matrix<double, 3, 4>::Zero();
  H(0, 0) = d1;
  H(1, 1) = d2;
  H(2, 3) = d1;
  if (y.has_serial || y.has_angle) {
    // (5.23): P^ = P~ - P~ H^T (H P~ H^T + Rv)^-1 H P~.
    const Eigen::Matrix<double, 4, 3> PHt = prior_P_ * H.transpose();
    const CrankMeasurementCovariance S = H * PHt + p_.Rv;
    const Eigen::LDLT<CrankMeasurementCovariance> S_ldlt(S);
    posterior_P_ = prior_P_ - PHt * S_ldlt.solve(PHt.transpose());
    posterior_P_ = 0.5 * (posterior_P_ + posterior_P_.transpose()).eval();
    // (5.24): x^ = x~ + P^ H^T Rv^-1 (y - H x~); the angle innovation wraps.
    Eigen::Vector3d innovation;
    innovation(0) = d1 * (y.cadence_T_rpm - prior_(0));
    innovation(1) = d2 * wrap_degrees_signed(y.angle_deg - prior_(1));
    innovation(2) = d1 * (y.motor_moment_Nm - prior_(3));
    const Eigen::LDLT<CrankMeasurementCovariance> Rv_ldlt(p_.Rv);
    posterior_ = prior_ + posterior_P_ * H.transpose() * Rv_ldlt.solve(innovation);
    posterior_(1) = wrap_degrees(posterior_(1));
  } else {
    posterior_ = prior_;
    posterior_P_ = prior_P_;
  }
  // (5.25): x~(l+1) = f(x^(l)), (5.22).
  const double tk = p_.step_s * kDegPerSecondPerRpm;
  prior_ = posterior_;
  prior_(1) = wrap_degrees(posterior_(1) + tk * posterior_(2) * posterior_(0));
  // (5.26): P~(l+1) = Phi P^ Phi^T + Rw, Phi = df/dx at x^.
  CrankCovariance Phi = CrankCovariance::Identity();
  Phi(1, 0) = tk * posterior_(2);
  Phi(1, 2) = tk * posterior_(0);
  prior_P_ = Phi * posterior_P_ * Phi.transpose() + p_.Rw;
}

}  // namespace fesctl::estimation
