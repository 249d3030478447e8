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
  /// One journal row for the observer (after step(); every t_k).
  void report(const std::string& stage, double setting, const CalibrationObserver& on_sample) const {
    if (!on_sample) return;
    ErgometerCalibrationSample s;
    s.stage = stage;
    s.t_s = ergometer.time_s();
    s.setting = setting;
    s.cadence_raw = ergometer.last_serial_sample().cadence_raw;
    s.moment_raw = ergometer.last_serial_sample().moment_raw;
    s.angle_count = ergometer.absolute_angle_count();
    s.ekf_angle_deg = ekf.angle_deg();
    s.ekf_cadence_rpm = ekf.cadence_rpm();
    s.ekf_k_omega = ekf.k_omega();
    s.true_angle_deg = ergometer.true_angle_deg();
    s.true_cadence_rpm = ergometer.true_cadence_rpm();
    s.true_motor_moment_Nm = ergometer.motor_moment_Nm();
    s.load_moment_Nm = ergometer.load_moment_Nm();
    s.pedalling_torque_Nm = ergometer.pedalling_torque_Nm();
    on_sample(s);
  }
  plants::MotorisedErgometer ergometer;
  estimation::CrankEkf ekf;
  std::uint32_t last_sequence = 0;
};

std::string stage_name(double cadence_rpm) {
  const long c = std::lround(cadence_rpm);
  return "moment_" + std::string(c < 0 ? "minus" : "plus") + std::to_string(std::abs(c)) + "rpm";
}

/// phi(t) = phi_0 + w_0' t + sum_k (c_k cos(k w_0 t) + s_k sin(k w_0 t)), k = 1..kHarmonics,
/// fitted to the unwrapped absolute angle of one constant-reference run; w_0 from a first
/// straight-line fit. The load (5.9) is periodic in the angle, so is the speed ripple the
/// built-in loop leaves; the fit differentiates it analytically instead of differencing a
/// quantised signal.
constexpr int kHarmonics = 3;

struct RevolutionHarmonics {
  double w0 = 0.0;
  Eigen::VectorXd theta;  // [phi_0, w_0', c_1, s_1, ...]
  double angle_rad(double t) const {
    double a = theta(0) + theta(1) * t;
    for (int k = 1; k <= kHarmonics; ++k)
      a += theta(2 * k) * std::cos(k * w0 * t) + theta(2 * k + 1) * std::sin(k * w0 * t);
    return a;
  }
  double speed_rad_s(double t) const {
    double v = theta(1);
    for (int k = 1; k <= kHarmonics; ++k)
      v += k * w0 * (-theta(2 * k) * std::sin(k * w0 * t) + theta(2 * k + 1) * std::cos(k * w0 * t));
    return v;
  }
  double acceleration_rad_s2(double t) const {
    double a = 0.0;
    for (int k = 1; k <= kHarmonics; ++k)
      a -= k * k * w0 * w0 * (theta(2 * k) * std::cos(k * w0 * t) + theta(2 * k + 1) * std::sin(k * w0 * t));
    return a;
  }
};

RevolutionHarmonics fit_revolution_harmonics(const std::vector<double>& t_s,
                                             const std::vector<double>& angle_rad) {
  const auto n = static_cast<Eigen::Index>(t_s.size());
  Eigen::MatrixXd line(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    line.row(i) << 1.0, t_s[static_cast<std::size_t>(i)];
    y(i) = angle_rad[static_cast<std::size_t>(i)];
  }
  RevolutionHarmonics h;
  h.w0 = least_squares(line, y, "crank speed").theta(1);
  Eigen::MatrixXd A(n, 2 + 2 * kHarmonics);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = t_s[static_cast<std::size_t>(i)];
    A(i, 0) = 1.0;
    A(i, 1) = t;
    for (int k = 1; k <= kHarmonics; ++k) {
      A(i, 2 * k) = std::cos(k * h.w0 * t);
      A(i, 2 * k + 1) = std::sin(k * h.w0 * t);
    }
  }
  h.theta = least_squares(A, y, "revolution harmonics").theta;
  return h;
}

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

ErgometerCalibrationResult run_ergometer_calibration(const ErgometerCalibrationOptions& o,
                                                     const CalibrationObserver& on_sample) {
  o.validate();
  ErgometerCalibrationResult result;
  result.truth = o.device.truth;
  devices::ErgometerCalibration cal;  // starts from the device's nominal values (thesis numbers)

  // 1. Motor moment (5.6)-(5.9). Per serial sample: [raw, 1, sign(w), w, -dw/dt] theta
  //    = -m_L(phi) (5.7). The built-in loop holds the IR-compensated cadence omega_T (5.4)
  //    constant, not the crank speed: omega_T = (k_v w + i (R - R^)) / k^_v, so the true
  //    speed ripples with the motor current that balances the weight while omega_T (and
  //    the EKF's cadence k_omega omega_T, which follows it) stays flat. J_c dw/dt of (5.7)
  //    is then in phase with the weight's moment and dropping it, as (5.8) does, biases
  //    k_ma low by a few per cent (the thesis's built-in-controller column: -4.8 %). The
  //    ripple is periodic in the revolution, so the angle, speed and acceleration are taken
  //    from one least-squares fit of the absolute angle of the whole run (revolution
  //    harmonics, fit_revolution_harmonics) and J_c is kept as a nuisance parameter. The
  //    fit as printed in (5.8) (dw/dt = 0, EKF angle and cadence) is reported as
  //    motor_moment_constant_speed.
  std::vector<double> raw, w, phi, accel, t_row, cadence_row;
  std::vector<double> w_ekf, phi_ekf;
  std::vector<RevolutionHarmonics> harmonics;  // per run
  std::vector<std::size_t> run_of_row;
  for (const double cadence : o.cadences_rpm) {
    Bench b(o.device);
    b.ergometer.set_calibration_weight_kg(o.weight_kg);
    b.ergometer.set_lower_limit(150);
    b.ergometer.set_upper_limit(150);
    b.ergometer.set_cadence_reference(static_cast<int>(std::lround(cadence / 0.75)));
    b.run(o.settle_s, cal);
    const std::string stage = stage_name(cadence);
    std::vector<double> t_angle, angle_unwrapped;
    struct Row {
      double t_s, raw, w_ekf, phi_ekf;
    };
    std::vector<Row> run;
    double previous = 0.0, turns = 0.0;
    for (int l = 0; l < static_cast<int>(std::lround(o.record_s / kStep_s)); ++l) {
      const bool serial = b.step(cal);
      const double a = (b.ergometer.absolute_angle_count() + 0.5) * (2.0 * std::numbers::pi / 256.0);
      if (!angle_unwrapped.empty()) {
        if (a - previous > std::numbers::pi) turns -= 1.0;
        if (a - previous < -std::numbers::pi) turns += 1.0;
      }
      previous = a;
      t_angle.push_back(b.ergometer.time_s());
      angle_unwrapped.push_back(a + 2.0 * std::numbers::pi * turns);
      if (serial) {
        const plants::ErgometerSerialSample& s = b.ergometer.last_serial_sample();
        run.push_back(
            {s.t_s, static_cast<double>(s.moment_raw), b.ekf.cadence_rpm() * kRadSPerRpm, b.ekf.angle_rad()});
      }
      b.report(stage, cadence, on_sample);
    }
    harmonics.push_back(fit_revolution_harmonics(t_angle, angle_unwrapped));
    for (const Row& r : run) {
      raw.push_back(r.raw);
      t_row.push_back(r.t_s);
      cadence_row.push_back(cadence);
      run_of_row.push_back(harmonics.size() - 1);
      w_ekf.push_back(r.w_ekf);
      phi_ekf.push_back(r.phi_ekf);
    }
  }
  const auto n_rows = static_cast<Eigen::Index>(raw.size());
  const double weight_moment_Nm = o.weight_kg * 9.81 * o.device.crank_arm_length_m;
  // The device smooths the moment before it sends it (first order, the firmware's signal
  // time constant, 10 ms): its count lags the crank's state. The crank's angle, speed and
  // acceleration are evaluated that much earlier. The lag cannot be fitted: k_ma and J_c
  // trade off against it at an almost unchanged residual (docs/ergometer.md); left out,
  // J_c and k_ma absorb it (k_ma +2.6 %).
  Eigen::MatrixXd A(n_rows, 5), A_constant_speed(n_rows, 4);
  Eigen::VectorXd y(n_rows), y_constant_speed(n_rows);
  auto build = [&](double delay_s) {
    w.assign(raw.size(), 0.0);
    phi.assign(raw.size(), 0.0);
    accel.assign(raw.size(), 0.0);
    for (Eigen::Index i = 0; i < n_rows; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const RevolutionHarmonics& h = harmonics[run_of_row[k]];
      const double t = t_row[k] - delay_s;
      w[k] = h.speed_rad_s(t);
      phi[k] = h.angle_rad(t);
      accel[k] = h.acceleration_rad_s2(t);
      A.row(i) << raw[k], 1.0, w[k] > 0.0 ? 1.0 : -1.0, w[k], -accel[k];
      y(i) = weight_moment_Nm * std::cos(phi[k]);  // -m_L (5.9)
    }
  };
  const double moment_delay_s = o.device.sensed_signal_time_constant_s;
  build(moment_delay_s);
  for (Eigen::Index i = 0; i < n_rows; ++i) {
    const auto k = static_cast<std::size_t>(i);
    A_constant_speed.row(i) << raw[k], 1.0, w_ekf[k] > 0.0 ? 1.0 : -1.0, w_ekf[k];
    y_constant_speed(i) = weight_moment_Nm * std::cos(phi_ekf[k]);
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
  m.moment_delay_s = moment_delay_s;
  m.inertia_std_kgm2 = mm.std(4);
  const LeastSquares cs = least_squares(A_constant_speed, y_constant_speed, "motor moment at constant speed");
  fill(cs, result.motor_moment_constant_speed);
  // The curves of Figs. 5.8-5.9: calibrated moment against the moment the model says the
  // motor had to give.
  auto trace = [&](const LeastSquares& ls, bool with_inertia) {
    MotorMomentTrace tr;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const double wk = with_inertia ? w[k] : w_ekf[k];
      const double phik = with_inertia ? phi[k] : phi_ekf[k];
      tr.t_s.push_back(t_row[k]);
      tr.cadence_setting_rpm.push_back(cadence_row[k]);
      tr.measured_Nm.push_back(ls.theta(0) * raw[k] + ls.theta(1));
      double reference =
          weight_moment_Nm * std::cos(phik) - ls.theta(2) * (wk > 0.0 ? 1.0 : -1.0) - ls.theta(3) * wk;
      if (with_inertia) reference += ls.theta(4) * accel[k];
      tr.reference_Nm.push_back(reference);
    }
    return tr;
  };
  result.motor_moment_trace = trace(mm, true);
  result.motor_moment_constant_speed_trace = trace(cs, false);
  cal.k_ma_Nm = m.k_ma;
  cal.k_mb_Nm = m.k_mb;

  // 2. Static compensation (5.10)-(5.11) for the identified friction.
  result.static_compensation.scm = cal.static_compensation_setting(-m.M_s);
  result.static_compensation.moment_Nm = cal.k_ma_Nm * result.static_compensation.scm + cal.k_mb_Nm;
  const double Ms_hat = result.static_compensation.moment_Nm;

  // 3. Moment-limit staircases (5.12)-(5.13): mean(m_M^C*) - M^_s at each level.
  auto staircase = [&](bool lower, const std::vector<int>& levels, LimitStaircaseTrace& steps_trace) {
    const std::string stage = lower ? "lower_limit" : "upper_limit";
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
      if (lower)
        b.ergometer.set_lower_limit(level);
      else
        b.ergometer.set_upper_limit(level);
      const int hold = static_cast<int>(std::lround(o.step_hold_s / kStep_s));
      const int average_from = hold - static_cast<int>(std::lround(o.step_average_s / kStep_s));
      double sum = 0.0;
      int n = 0;
      for (int l = 0; l < hold; ++l) {
        if (b.step(cal)) {
          const double moment = cal.motor_moment_Nm(b.ergometer.last_serial_sample().moment_raw) - Ms_hat;
          steps_trace.t_s.push_back(b.ergometer.time_s());
          steps_trace.level.push_back(level);
          steps_trace.moment_minus_compensation_Nm.push_back(moment);
          if (l >= average_from) {
            sum += moment;
            ++n;
          }
        }
        b.report(stage, level, on_sample);
      }
      points.emplace_back(level, sum / n);
    }
    return points;
  };
  const auto lower = staircase(true, o.lower_steps, result.lower_limit_trace);
  Eigen::MatrixXd Al(static_cast<Eigen::Index>(lower.size()), 2);
  Eigen::VectorXd yl(static_cast<Eigen::Index>(lower.size()));
  for (std::size_t i = 0; i < lower.size(); ++i) {
    Al.row(static_cast<Eigen::Index>(i)) << lower[i].first, 1.0;
    yl(static_cast<Eigen::Index>(i)) = lower[i].second;
  }
  const LeastSquares ll = least_squares(Al, yl, "lower moment limit");
  const auto upper = staircase(false, o.upper_steps, result.upper_limit_trace);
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
    const std::string stage = "cadence_reference";
    for (int l = 0; l < static_cast<int>(std::lround(15.0 / kStep_s)); ++l) {
      b.step(cal);
      b.report(stage, c.cadence_rpm, on_sample);
    }
    double k = 0.0;
    int n = 0;
    for (int l = 0; l < 1000; ++l, ++n) {
      b.step(cal);
      b.report(stage, c.cadence_rpm, on_sample);
      k += b.ekf.k_omega();
    }
    c.k_omega = k / n;
    c.cad_r = cal.cadence_reference_setting(c.cadence_rpm, c.k_omega);
    b.ergometer.set_cadence_reference(c.cad_r);
    for (int l = 0; l < static_cast<int>(std::lround(5.0 / kStep_s)); ++l) {
      b.step(cal);
      b.report(stage, c.cad_r, on_sample);
    }
    double cadence_sum = 0.0;
    for (int l = 0; l < 1000; ++l) {
      b.step(cal);
      b.report(stage, c.cad_r, on_sample);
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
    return nlohmann::json{{"k_ma", c.k_ma},
                          {"k_mb", c.k_mb},
                          {"M_s", c.M_s},
                          {"k_f", c.k_f},
                          {"k_ma_std", c.k_ma_std},
                          {"k_mb_std", c.k_mb_std},
                          {"M_s_std", c.M_s_std},
                          {"k_f_std", c.k_f_std},
                          {"inertia_kgm2", c.inertia_kgm2},
                          {"inertia_std_kgm2", c.inertia_std_kgm2},
                          {"moment_delay_s", c.moment_delay_s},
                          {"residual_std_Nm", c.residual_std_Nm},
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
