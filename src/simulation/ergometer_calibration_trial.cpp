#include "fesctl/simulation/ergometer_calibration_trial.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "fesctl/devices/ergometer_calibration.hpp"
#include "fesctl/estimation/crank_ekf.hpp"

namespace fesctl::simulation {

namespace {

constexpr double kStep_s = 0.005;  // EKF t_k
constexpr double kRadSPerRpm = 2.0 * std::numbers::pi / 60.0;

struct LeastSquares {
  Eigen::VectorXd theta, std;
  double residual_std = 0.0;
};

/// theta = argmin |A theta - b|, with sigma^2 (A'A)^-1 (sigma^2 = RSS / (n - p)).
LeastSquares least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const char* what) {
  if (A.rows() <= A.cols())
    throw std::runtime_error(std::string("ergometer calibration: ") + what + ": " + std::to_string(A.rows()) +
                             " samples for " + std::to_string(A.cols()) + " parameters");
  LeastSquares r;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < A.cols())
    throw std::runtime_error(std::string("ergometer calibration: ") + what + ": the regressors are collinear");
  r.theta = qr.solve(b);
  const Eigen::VectorXd e = A * r.theta - b;
  const double s2 = e.squaredNorm() / static_cast<double>(A.rows() - A.cols());
  const Eigen::MatrixXd cov = s2 * (A.transpose() * A).inverse();
  r.std = cov.diagonal().cwiseSqrt();
  r.residual_std = std::sqrt(e.squaredNorm() / static_cast<double>(A.rows()));
  return r;
}

/// The ergometer with the EKF of configuration 2 on its absolute sensor.
struct Bench {
  explicit Bench(const plants::ErgometerParameters& p)
      : ergometer(p), ekf(estimation::CrankEkfParameters::configuration2()) {}
  /// One t_k step; true when a new serial sample arrived.
  bool step(const devices::ErgometerCalibration& cal) {
    ergometer.advance(kStep_s);
    estimation::CrankMeasurement y;
    const plants::ErgometerSerialSample& s = ergometer.last_serial_sample();
    y.has_serial = s.sequence != last_sequence;
    last_sequence = s.sequence;
    y.cadence_T_rpm = cal.sensed_cadence_rpm(s.cadence_raw);
    y.motor_moment_Nm = cal.motor_moment_Nm(s.moment_raw);
    y.has_angle = true;
    y.angle_deg = (ergometer.absolute_angle_count() + 0.5) * (360.0 / 256.0);
    ekf.step(y);
    return y.has_serial;
  }
  void run(double duration_s, const devices::ErgometerCalibration& cal) {
    for (int l = 0; l < static_cast<int>(std::lround(duration_s / kStep_s)); ++l) step(cal);
  }
  plants::MotorisedErgometer ergometer;
  estimation::CrankEkf ekf;
  std::uint32_t last_sequence = 0;
};

}  // namespace

void ErgometerCalibrationOptions::validate() const {
  device.validate();
  if (!(weight_kg > 0.0)) throw std::invalid_argument("ergometer calibration: weight_kg = " + std::to_string(weight_kg) + " must be > 0");
  if (cadences_rpm.size() < 2) throw std::invalid_argument("ergometer calibration: cadences_rpm needs >= 2 speeds");
  bool positive = false, negative = false;
  for (const double c : cadences_rpm) {
    if (!(std::abs(c) >= 5.0) || std::abs(c) > 60.0)
      throw std::invalid_argument("ergometer calibration: cadences_rpm contains " + std::to_string(c) +
                                  " (|c| must be in 5..60 rpm, the device's range)");
    (c > 0.0 ? positive : negative) = true;
  }
  if (!positive || !negative)
    throw std::invalid_argument("ergometer calibration: cadences_rpm needs positive and negative speeds (M_s and k_b)");
  if (!(settle_s >= 0.0) || !(record_s > 0.0)) throw std::invalid_argument("ergometer calibration: settle_s/record_s");
  if (lower_steps.size() < 3 || upper_steps.size() < 2)
    throw std::invalid_argument("ergometer calibration: lower_steps needs >= 3 and upper_steps >= 2 levels");
  if (!(step_average_s > 0.0) || !(step_hold_s > step_average_s))
    throw std::invalid_argument("ergometer calibration: step_hold_s = " + std::to_string(step_hold_s) +
                                " must exceed step_average_s = " + std::to_string(step_average_s));
  if (!(pedalling_rpm >= 10.0)) throw std::invalid_argument("ergometer calibration: pedalling_rpm = " + std::to_string(pedalling_rpm) + " must be >= 10");
}

ErgometerCalibrationResult run_ergometer_calibration(const ErgometerCalibrationOptions& o) {
  o.validate();
  ErgometerCalibrationResult result;
  result.truth = o.device.truth;
  devices::ErgometerCalibration cal;  // starts from the device's nominal values (thesis numbers)

  // 1. Motor moment (5.6)-(5.9). Per serial sample: [raw, 1, sign(w), w, -dw/dt] theta
  //    = -m_L(phi). (5.8) assumes dw/dt = 0; under the built-in controller the weight makes
  //    the speed ripple, so (5.7)'s J_c dw/dt is kept as a nuisance regressor (central
  //    difference of the EKF cadence over the neighbouring samples). The fit without it,
  //    as printed in (5.8), is reported as motor_moment_constant_speed.
  struct Row {
    double raw, w_rad_s, phi;
  };
  std::vector<double> raw, w, phi, accel;
  for (const double cadence : o.cadences_rpm) {
    Bench b(o.device);
    b.ergometer.set_calibration_weight_kg(o.weight_kg);
    b.ergometer.set_lower_limit(150);
    b.ergometer.set_upper_limit(150);
    b.ergometer.set_cadence_reference(static_cast<int>(std::lround(cadence / 0.75)));
    b.run(o.settle_s, cal);
    std::vector<Row> run;
    for (int l = 0; l < static_cast<int>(std::lround(o.record_s / kStep_s)); ++l) {
      if (!b.step(cal)) continue;
      run.push_back({static_cast<double>(b.ergometer.last_serial_sample().moment_raw),
                     b.ekf.cadence_rpm() * kRadSPerRpm, b.ekf.angle_rad()});
    }
    const double dt = o.device.serial_period_s;
    for (std::size_t i = 1; i + 1 < run.size(); ++i) {
      raw.push_back(run[i].raw);
      w.push_back(run[i].w_rad_s);
      phi.push_back(run[i].phi);
      accel.push_back((run[i + 1].w_rad_s - run[i - 1].w_rad_s) / (2.0 * dt));
    }
  }
  const auto n_rows = static_cast<Eigen::Index>(raw.size());
  Eigen::MatrixXd A(n_rows, 5);
  Eigen::VectorXd y(n_rows);
  for (Eigen::Index i = 0; i < n_rows; ++i) {
    const auto k = static_cast<std::size_t>(i);
    A.row(i) << raw[k], 1.0, w[k] > 0.0 ? 1.0 : -1.0, w[k], -accel[k];
    y(i) = o.weight_kg * 9.81 * o.device.crank_arm_length_m * std::cos(phi[k]);  // -m_L (5.9)
  }
  auto fill = [&](const LeastSquares& ls, MotorMomentCalibration& m) {
    m.k_ma = ls.theta(0);
    m.k_mb = ls.theta(1);
    m.M_s = ls.theta(2);
    m.k_f = ls.theta(3);
    m.k_ma_std = ls.std(0);
    m.k_mb_std = ls.std(1);
    m.M_s_std = ls.std(2);
    m.k_f_std = ls.std(3);
    m.residual_std_Nm = ls.residual_std;
    m.samples = static_cast<int>(n_rows);
  };
  const LeastSquares mm = least_squares(A, y, "motor moment");
  MotorMomentCalibration& m = result.motor_moment;
  fill(mm, m);
  m.inertia_kgm2 = mm.theta(4);
  m.inertia_std_kgm2 = mm.std(4);
  fill(least_squares(A.leftCols(4), y, "motor moment at constant speed"), result.motor_moment_constant_speed);
  cal.k_ma_Nm = m.k_ma;
  cal.k_mb_Nm = m.k_mb;

  // 2. Static compensation (5.10)-(5.11) for the identified friction.
  result.static_compensation.scm = cal.static_compensation_setting(-m.M_s);
  result.static_compensation.moment_Nm = cal.k_ma_Nm * result.static_compensation.scm + cal.k_mb_Nm;
  const double Ms_hat = result.static_compensation.moment_Nm;

  // 3. Moment-limit staircases (5.12)-(5.13): mean(m_M^C*) - M^_s at each level.
  auto staircase = [&](bool lower, const std::vector<int>& levels) {
    Bench b(o.device);
    b.ergometer.set_static_compensation(result.static_compensation.scm);
    b.ergometer.set_cadence_reference(lower ? 0 : 80);
    b.ergometer.set_lower_limit(0);
    b.ergometer.set_upper_limit(0);
    b.ergometer.set_pedalling_cadence_rpm(o.pedalling_rpm);
    b.ergometer.start(0.0, o.pedalling_rpm);
    b.run(o.settle_s, cal);
    std::vector<std::pair<double, double>> points;
    for (const int level : levels) {
      if (lower) b.ergometer.set_lower_limit(level); else b.ergometer.set_upper_limit(level);
      b.run(o.step_hold_s - o.step_average_s, cal);
      double sum = 0.0;
      int n = 0;
      for (int l = 0; l < static_cast<int>(std::lround(o.step_average_s / kStep_s)); ++l)
        if (b.step(cal)) {
          sum += cal.motor_moment_Nm(b.ergometer.last_serial_sample().moment_raw);
          ++n;
        }
      points.emplace_back(level, sum / n - Ms_hat);
    }
    return points;
  };
  const auto lower = staircase(true, o.lower_steps);
  Eigen::MatrixXd Al(static_cast<Eigen::Index>(lower.size()), 2);
  Eigen::VectorXd yl(static_cast<Eigen::Index>(lower.size()));
  for (std::size_t i = 0; i < lower.size(); ++i) {
    Al.row(static_cast<Eigen::Index>(i)) << lower[i].first, 1.0;
    yl(static_cast<Eigen::Index>(i)) = lower[i].second;
  }
  const LeastSquares ll = least_squares(Al, yl, "lower moment limit");
  const auto upper = staircase(false, o.upper_steps);
  Eigen::MatrixXd Au(static_cast<Eigen::Index>(upper.size()), 1);
  Eigen::VectorXd yu(static_cast<Eigen::Index>(upper.size()));
  for (std::size_t i = 0; i < upper.size(); ++i) {
    Au(static_cast<Eigen::Index>(i), 0) = upper[i].first;
    yu(static_cast<Eigen::Index>(i)) = upper[i].second;
  }
  const LeastSquares lu = least_squares(Au, yu, "upper moment limit");
  MomentLimitCalibration& lim = result.moment_limits;
  lim.k_lower_a = ll.theta(0);
  lim.k_lower_b = ll.theta(1);
  lim.k_lower_a_std = ll.std(0);
  lim.k_lower_b_std = ll.std(1);
  lim.k_upper_a = lu.theta(0);
  lim.k_upper_a_std = lu.std(0);

  // 4. Cadence reference (5.16)-(5.17): k_omega from an isokinetic run, then cad_r.
  {
    Bench b(o.device);
    b.ergometer.set_lower_limit(150);
    b.ergometer.set_upper_limit(150);
    CadenceReferenceSetting& c = result.cadence_reference;
    b.ergometer.set_cadence_reference(static_cast<int>(std::lround(c.cadence_rpm / 0.75)));
    b.run(15.0, cal);
    double k = 0.0;
    int n = 0;
    for (int l = 0; l < 1000; ++l, ++n) {
      b.step(cal);
      k += b.ekf.k_omega();
    }
    c.k_omega = k / n;
    c.cad_r = cal.cadence_reference_setting(c.cadence_rpm, c.k_omega);
    b.ergometer.set_cadence_reference(c.cad_r);
    b.run(5.0, cal);
    double cadence_sum = 0.0;
    for (int l = 0; l < 1000; ++l) {
      b.step(cal);
      cadence_sum += b.ergometer.true_cadence_rpm();
    }
    c.achieved_cadence_rpm = cadence_sum / 1000.0;
  }
  return result;
}

nlohmann::json to_json(const ErgometerCalibrationResult& r) {
  const MotorMomentCalibration& m = r.motor_moment;
  const MomentLimitCalibration& l = r.moment_limits;
  const plants::ErgometerTruth& t = r.truth;
  auto moment = [](const MotorMomentCalibration& c) {
    return nlohmann::json{{"k_ma", c.k_ma}, {"k_mb", c.k_mb}, {"M_s", c.M_s}, {"k_f", c.k_f},
                          {"k_ma_std", c.k_ma_std}, {"k_mb_std", c.k_mb_std}, {"M_s_std", c.M_s_std},
                          {"k_f_std", c.k_f_std}, {"inertia_kgm2", c.inertia_kgm2},
                          {"inertia_std_kgm2", c.inertia_std_kgm2}, {"residual_std_Nm", c.residual_std_Nm},
                          {"samples", c.samples}};
  };
  return {{"motor_moment", moment(m)},
          {"motor_moment_constant_speed", moment(r.motor_moment_constant_speed)},
          {"moment_limits",
           {{"k_lower_a", l.k_lower_a}, {"k_lower_b", l.k_lower_b}, {"k_upper_a", l.k_upper_a},
            {"k_lower_a_std", l.k_lower_a_std}, {"k_lower_b_std", l.k_lower_b_std}, {"k_upper_a_std", l.k_upper_a_std}}},
          {"static_compensation", {{"scm", r.static_compensation.scm}, {"moment_Nm", r.static_compensation.moment_Nm}}},
          {"cadence_reference",
           {{"cadence_rpm", r.cadence_reference.cadence_rpm}, {"k_omega", r.cadence_reference.k_omega},
            {"cad_r", r.cadence_reference.cad_r}, {"achieved_cadence_rpm", r.cadence_reference.achieved_cadence_rpm}}},
          {"truth",
           {{"k_ma", t.k_ma_Nm}, {"k_mb", t.k_mb_Nm}, {"M_s", t.static_friction_Nm}, {"k_f", t.damping_Nms},
            {"k_lower_a", t.k_lower_a_Nm}, {"k_lower_b", t.k_lower_b_Nm}, {"k_upper_a", t.k_upper_a_Nm}}}};
}

}  // namespace fesctl::simulation
