#include "fesctl/sessions/work_rate/work_rate_session.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/control/rst.hpp"
#include "fesctl/control/self_tuning_torque.hpp"
#include "fesctl/design/design.hpp"
#include "fesctl/design/design_spec_toml.hpp"
#include "fesctl/estimation/passive_torque_table.hpp"
#include "fesctl/plants/cyclist_parameters.hpp"
#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/sessions/motor_cadence/motor_commands.hpp"

namespace fesctl::sessions {

namespace {

constexpr double kRadPerRpm = 2.0 * std::numbers::pi / 60.0;

const std::vector<stim::MuscleGroup> kMuscles{stim::MuscleGroup::quadriceps,
                                              stim::MuscleGroup::hamstrings};  // Table 5.6

ErgometerRigSettings rig_settings(const WorkRateConfig& c) {
  ErgometerRigSettings s;
  s.subject = c.subject;
  s.seed = c.seed;
  s.tick_s = 1e-3 * c.loop.tick_ms;
  s.controller_every_ticks = c.loop.controller_every_ticks;
  s.stimulation_every_ticks = c.loop.stimulation_every_ticks;
  s.onset_ramp_pulses = c.loop.onset_ramp_pulses;
  s.max_pulse_width_us = c.loop.max_pulse_width_us;
  s.max_cadence_rpm = c.loop.max_cadence_rpm;
  return s;
}

/// The customised motor cadence controller (§5.7) for omega_r: the design file on its plant
/// (5.34) with N from (5.33); refused when its margins fail.
design::Design motor_design(const WorkRateConfig& c) {
  design::DesignProblem p = design::load_design_problem(c.motor_design_path());
  if (p.spec.repetitive) {
    // (5.33): N = floor(1 / (omega_r t_s)), omega_r in revolutions per second
    p.spec.repetitive->period_samples =
        static_cast<int>(std::floor(1.0 / (c.cadence_rpm / 60.0 * c.controller_Ts_s()) + 1e-9));
  }
  design::Design d = design::design_controller(p.plant, p.spec);
  const std::vector<std::string> v = design::margin_violations(*d.analysis);
  if (!v.empty())
    throw std::invalid_argument(fmt::format("motor_design_file = '{}': the design fails its margins: {}",
                                            c.motor_design_file, v.front()));
  return d;
}

/// The rig with the motor holding omega_r under the customised controller.
struct MotorRig {
  MotorRig(const WorkRateConfig& c, const design::Design& d)
      : rig(rig_settings(c), ergometer_pattern(c.subject, kMuscles)), motor(d.feedback_rst, d.rst, 0.0) {
    rig.start(0.0, c.cadence_rpm);
    rig.duty_cycle_mode();
    const double gain = d.plant.dc_gain();
    motor.reset(gain > 0.0 ? c.cadence_rpm / gain : 0.0, c.cadence_rpm, c.cadence_rpm);
  }
  ErgometerRig rig;
  SwitchedRst motor;
};

/// Averages the 20 ms samples of the trace over each crank revolution, which ends when the
/// estimated angle passes 0 deg (6.4)-(6.5).
class RevolutionAverager {
 public:
  explicit RevolutionAverager(const estimation::PassiveTorqueTable& lut) : lut_(lut) {}
  /// The newest trace row; true when it closed a revolution (then the means are valid).
  bool add(const ErgometerTrace& t) noexcept {
    const std::size_t i = t.size() - 1;
    const double angle = t.angle_deg[i];
    const bool wrapped = started_ && angle < last_angle_ - 180.0;
    last_angle_ = angle;
    if (wrapped && full_ && n_ > 0) {
      torque_Nm = sum_torque_ / n_;
      torque_true_Nm = sum_true_ / n_;
      power_W = sum_power_ / n_;
      power_true_W = sum_power_true_ / n_;
      cadence_rpm = sum_cadence_ / n_;
    }
    const bool closed = wrapped && full_ && n_ > 0;
    if (wrapped) {
      full_ = true;  // the first revolution starts here
      n_ = 0;
      sum_torque_ = sum_true_ = sum_power_ = sum_power_true_ = sum_cadence_ = 0.0;
    }
    started_ = true;
    const double m_A = lut_.active_torque_Nm(t.motor_moment_Nm[i], angle);  // (5.29)
    sum_torque_ += m_A;
    sum_true_ += t.active_torque_Nm[i];
    sum_power_ += t.cadence_rpm[i] * kRadPerRpm * m_A;  // (6.2)
    sum_power_true_ += t.true_cadence_rpm[i] * kRadPerRpm * t.active_torque_Nm[i];
    sum_cadence_ += t.cadence_rpm[i];
    ++n_;
    return closed;
  }
  double torque_Nm = 0.0, torque_true_Nm = 0.0, power_W = 0.0, power_true_W = 0.0, cadence_rpm = 0.0;

 private:
  const estimation::PassiveTorqueTable& lut_;
  bool started_ = false, full_ = false;
  double last_angle_ = 0.0;
  int n_ = 0;
  double sum_torque_ = 0.0, sum_true_ = 0.0, sum_power_ = 0.0, sum_power_true_ = 0.0, sum_cadence_ = 0.0;
};

void push_revolution(RevolutionTrace& r, double t, const RevolutionAverager& a, double pw) {
  r.t_s.push_back(t);
  r.work_rate_W.push_back(a.power_W);
  r.work_rate_true_W.push_back(a.power_true_W);
  r.torque_Nm.push_back(a.torque_Nm);
  r.torque_true_Nm.push_back(a.torque_true_Nm);
  r.pulse_width_us.push_back(pw);
  r.cadence_rpm.push_back(a.cadence_rpm);
}

double true_threshold_us(const std::string& subject) {
  const plants::VirtualSubject s = plants::subject_preset(subject);
  const stim::PatternSettings p = ergometer_pattern(subject, kMuscles);
  double best = std::numeric_limits<double>::infinity();
  for (const stim::ChannelSettings& ch : p.channels) {
    for (const plants::MuscleParameters& m : s.cyclist.muscles) {
      if (m.channel == ch.channel && ch.current_mA > 0.0)
        best = std::min(best, m.threshold_charge_nC / ch.current_mA);  // nC / mA = us
    }
  }
  return best;
}

WorkRateTestPResult run_test_p(const WorkRateConfig& c, MotorRig& m, estimation::PassiveTorqueTable& lut) {
  ErgometerTrace trace;
  ErgometerPhase phase;
  phase.duration_s = c.test_p.duration_s;
  phase.motor = &m.motor;
  phase.reference_rpm = c.cadence_rpm;
  const ErgometerPhaseResult run = m.rig.run(phase, trace);
  if (!run.completed) throw std::runtime_error("Test P was stopped (" + run.stop_reason + ")");
  std::vector<double> angle, moment;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    if (trace.t_s[i] < c.test_p.settle_s) continue;
    angle.push_back(trace.angle_deg[i]);
    moment.push_back(trace.motor_moment_Nm[i]);
  }
  lut = estimation::PassiveTorqueTable::from_passive_trial(angle, moment, c.test_p.lut_bins);  // (5.28)
  WorkRateTestPResult r;
  r.passive_torque_Nm = lut.values();
  double sum = 0.0;
  for (double v : lut.values()) sum += v;
  r.passive_torque_mean_Nm = sum / static_cast<double>(lut.values().size());
  r.passive_power_W = -c.cadence_rpm * kRadPerRpm * r.passive_torque_mean_Nm;  // the legs resist: LUT < 0
  return r;
}

WorkRateTestTResult run_test_t(const WorkRateConfig& c, MotorRig& m,
                               const estimation::PassiveTorqueTable& lut) {
  WorkRateTestTResult r;
  r.threshold_us_true = true_threshold_us(c.subject);
  const WorkRateTestT& tt = c.test_t;
  const int steps = static_cast<int>(std::floor((tt.max_us - tt.start_us) / tt.step_us + 1e-9)) + 1;
  runtime::StepSchedule pw(tt.start_us);
  ErgometerTrace trace;
  ErgometerPhase phase;
  phase.duration_s = (steps * tt.revolutions_per_step + 2) * c.revolution_s() + 5.0;
  phase.motor = &m.motor;
  phase.pulse_width_us = &pw;
  phase.reference_rpm = c.cadence_rpm;
  RevolutionAverager avg(lut);
  m.rig.begin(phase, trace);
  int step = 0, revolutions = 0;
  double u = tt.start_us, step_sum = 0.0;
  while (step < steps && m.rig.tick(trace)) {
    if (trace.t_s.empty() || trace.t_s.back() != m.rig.time_s()) continue;  // not a controller tick
    if (!avg.add(trace)) continue;
    push_revolution(r.revolutions, m.rig.time_s(), avg, u);
    if (revolutions > 0) step_sum += avg.torque_Nm;  // the first revolution of a step is the transition
    if (++revolutions < tt.revolutions_per_step) continue;
    // the end of a step: a circle of Fig. 6.6
    r.step_pulse_width_us.push_back(u);
    r.step_torque_Nm.push_back(step_sum / (tt.revolutions_per_step - 1));
    revolutions = 0;
    step_sum = 0.0;
    ++step;
    u = tt.start_us + step * tt.step_us;
    pw = runtime::StepSchedule(u);
  }
  // u_thr: where the straight line (6.6) through the risen part of the static curve (torque
  // above rise_torque_Nm) crosses zero torque
  double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < r.step_torque_Nm.size(); ++i) {
    if (r.step_torque_Nm[i] < tt.rise_torque_Nm) continue;
    const double x = r.step_pulse_width_us[i], y = r.step_torque_Nm[i];
    n += 1.0;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double det = n * sxx - sx * sx;
  if (n >= 2.0 && det > 0.0) {
    const double slope = (n * sxy - sx * sy) / det;
    const double intercept = (sy - slope * sx) / n;
    if (slope > 0.0) {
      r.found = true;
      r.static_gain_Nm_per_us = slope;
      r.threshold_us = std::max(0.0, -intercept / slope);
    }
  }
  if (static_cast<int>(r.step_pulse_width_us.size()) < steps)
    throw std::runtime_error("Test T was stopped before the end of its staircase");
  return r;
}

double mean_tail(const RevolutionTrace& r, const std::vector<double>& v, double from_s, double to_s,
                 int last) {
  std::vector<double> w;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (r.t_s[i] >= from_s && r.t_s[i] < to_s) w.push_back(v[i]);
  const std::size_t n = std::min<std::size_t>(w.size(), static_cast<std::size_t>(last));
  double s = 0.0;
  for (std::size_t i = w.size() - n; i < w.size(); ++i) s += w[i];
  return n > 0 ? s / static_cast<double>(n) : 0.0;
}

WorkRateWrtResult run_test_wrt(const WorkRateConfig& c, const design::Design& motor,
                               const estimation::PassiveTorqueTable& lut, double threshold_us, double lambda,
                               nlohmann::json* timing) {
  const WorkRateTestWrt& w = c.test_wrt;
  MotorRig m(c, motor);
  {  // the motor settles before the test (the rider at rest)
    ErgometerTrace settle;
    ErgometerPhase p;
    p.duration_s = 5.0;
    p.motor = &m.motor;
    p.reference_rpm = c.cadence_rpm;
    m.rig.run(p, settle);
  }
  control::SelfTuningTorqueSettings s;
  s.threshold_us = threshold_us;
  s.max_pulse_width_us = c.loop.max_pulse_width_us;
  s.reference_rise_revolutions = w.reference_rise_revolutions;
  s.observer_rise_revolutions = w.observer_rise_revolutions;
  s.forgetting_factor = lambda;
  s.initial_gain_Nm_per_us = w.initial_gain_Nm_per_us;
  s.initial_covariance = w.initial_covariance;
  s.max_covariance = w.max_covariance;
  s.min_gain_Nm_per_us = w.min_gain_Nm_per_us;
  s.min_updates = w.min_updates;
  s.off_at_zero_reference = w.stimulation_off_at_zero_W;
  s.off_torque_Nm = w.off_torque_Nm;
  control::SelfTuningTorqueController ctl(s);
  const runtime::StepSchedule reference = c.work_rate_reference();
  const double omega_r = c.cadence_rpm * kRadPerRpm;  // rad/s for (6.3)
  const double a_r = ctl.reference_pole();

  WorkRateWrtResult r;
  r.forgetting_factor = lambda;
  runtime::StepSchedule pw(threshold_us);
  ErgometerPhase phase;
  phase.duration_s = w.duration_s;
  phase.motor = &m.motor;
  phase.pulse_width_us = &pw;
  phase.reference_rpm = c.cadence_rpm;
  RevolutionAverager avg(lut);
  const double t0 = m.rig.time_s();
  m.rig.begin(phase, r.trace);
  double model_W = 0.0, last_reference_W = 0.0;
  while (m.rig.tick(r.trace)) {
    if (r.trace.t_s.empty() || r.trace.t_s.back() != m.rig.time_s()) continue;
    if (!avg.add(r.trace)) continue;
    const double t = m.rig.time_s() - t0;
    const double W_r = reference.value_at(t);
    push_revolution(r.revolutions, t, avg, ctl.pulse_width_us());
    model_W = a_r * model_W + (1.0 - a_r) * last_reference_W;  // H_r (2.51): one revolution delay
    last_reference_W = W_r;
    r.revolutions.reference_W.push_back(W_r);
    r.revolutions.reference_model_W.push_back(model_W);
    const double u = ctl.step(W_r / omega_r, avg.torque_Nm);  // (6.3), (6.5)
    pw = runtime::StepSchedule(u);                            // held for the next revolution
    r.revolutions.gain_estimate_Nm_per_us.push_back(ctl.gain_estimate());
    r.revolutions.trusted.push_back(ctl.trusted() ? 1 : 0);
  }
  r.completed = m.rig.time_s() >= t0 + w.duration_s - 1e-6;
  r.stop_reason = r.completed ? "end_of_test" : "stopped by the supervision";
  if (timing != nullptr) *timing = timing_to_json(m.rig.timing());
  // shift the trace to the test's clock
  for (double& t : r.trace.t_s) t -= t0;

  const RevolutionTrace& rv = r.revolutions;
  r.redesigns = ctl.redesigns();
  r.held_designs = ctl.held_designs();
  r.final_gain_Nm_per_us = ctl.gain_estimate();
  r.gain_estimate_settled_s = settled_time(rv.t_s, rv.gain_estimate_Nm_per_us, 0.10);
  const double settled = r.gain_estimate_settled_s.value_or(w.duration_s);
  double se = 0.0;
  int n = 0;
  r.min_work_rate_W = std::numeric_limits<double>::infinity();
  r.pulse_width_min_us = std::numeric_limits<double>::infinity();
  r.pulse_width_max_us = -std::numeric_limits<double>::infinity();
  // the 0 W plateaus after settling: the revolutions with the stimulation off (u = 0 during the
  // revolution), and how long after the step to 0 W the stimulation went off
  double plateau_true = 0.0, plateau_est = 0.0, worst_true = 0.0, worst_est = 0.0, step_down_s = -1.0;
  int plateau_n = 0;
  bool any_plateau = false;
  const auto close_plateau = [&] {
    if (plateau_n > 0) {
      const double m_true = plateau_true / plateau_n, m_est = plateau_est / plateau_n;
      if (!any_plateau || std::abs(m_true) > std::abs(worst_true)) worst_true = m_true;
      if (!any_plateau || std::abs(m_est) > std::abs(worst_est)) worst_est = m_est;
      any_plateau = true;
    }
    plateau_true = plateau_est = 0.0;
    plateau_n = 0;
  };
  for (std::size_t i = 0; i < rv.size(); ++i) {
    const bool on = rv.pulse_width_us[i] > 0.0;
    if (i > 0 && on && rv.pulse_width_us[i - 1] > 0.0)
      r.max_pulse_width_change_us =
          std::max(r.max_pulse_width_change_us, std::abs(rv.pulse_width_us[i] - rv.pulse_width_us[i - 1]));
    if (!on) ++r.off_revolutions;
    if (on) {
      r.pulse_width_min_us = std::min(r.pulse_width_min_us, rv.pulse_width_us[i]);
      r.pulse_width_max_us = std::max(r.pulse_width_max_us, rv.pulse_width_us[i]);
    }
    const bool zero = !(rv.reference_W[i] > 0.0);
    if (!zero) close_plateau();
    if (zero && i > 0 && rv.reference_W[i - 1] > 0.0) step_down_s = rv.t_s[i];
    if (!zero) step_down_s = -1.0;
    if (zero && !on && step_down_s >= 0.0 && rv.t_s[i] >= settled) {
      if (plateau_n == 0) r.time_to_off_s = std::max(r.time_to_off_s, rv.t_s[i] - step_down_s);
      plateau_true += rv.work_rate_true_W[i];
      plateau_est += rv.work_rate_W[i];
      ++plateau_n;
    }
    if (rv.t_s[i] < settled) continue;
    const double e = rv.work_rate_W[i] - rv.reference_model_W[i];
    se += e * e;
    ++n;
    r.min_work_rate_W = std::min(r.min_work_rate_W, rv.work_rate_true_W[i]);
  }
  close_plateau();
  r.zero_plateau_work_rate_W = any_plateau ? worst_true : std::numeric_limits<double>::quiet_NaN();
  r.zero_plateau_work_rate_estimated_W = any_plateau ? worst_est : std::numeric_limits<double>::quiet_NaN();
  r.tracking_rms_error_W = n > 0 ? std::sqrt(se / n) : std::numeric_limits<double>::quiet_NaN();
  if (n == 0) r.min_work_rate_W = std::numeric_limits<double>::quiet_NaN();
  // fatigue: the first and the last W plateau
  const std::vector<double>& st = w.step_times_s;
  if (!st.empty()) {
    const double first_end = st.size() > 1 ? st[1] : w.duration_s;
    const double last_start = st[(st.size() - 1) / 2 * 2];
    const double last_end =
        (st.size() - 1) / 2 * 2 + 1 < st.size() ? st[(st.size() - 1) / 2 * 2 + 1] : w.duration_s;
    r.pulse_width_first_high_us = mean_tail(rv, rv.pulse_width_us, st[0], first_end, 5);
    r.pulse_width_last_high_us = mean_tail(rv, rv.pulse_width_us, last_start, last_end, 5);
    r.work_rate_first_high_W = mean_tail(rv, rv.work_rate_W, st[0], first_end, 5);
    r.work_rate_last_high_W = mean_tail(rv, rv.work_rate_W, last_start, last_end, 5);
  }
  return r;
}

/// The FES cadence LQG (§6.3) from the design file, S̄_d at the cadence frequency of omega_r.
design::Design cadence_design(const WorkRateConfig& c) {
  design::DesignProblem p = design::load_design_problem(c.cadence_design_path());
  const double omega_d = c.cadence_rpm * kRadPerRpm;  // the ripple of one revolution
  for (design::WeightingFactor& f : p.spec.Sd)
    if (f.kind == design::WeightingFactor::Kind::sinusoid) f.omega_rad_s = omega_d;
  if (p.spec.disturbance) {
    for (design::WeightingFactor& f : *p.spec.disturbance)
      if (f.kind == design::WeightingFactor::Kind::sinusoid) f.omega_rad_s = omega_d;
  }
  p.spec.u_min = 0.0;
  p.spec.u_max = c.loop.max_pulse_width_us;
  design::Design d = design::design_controller(p.plant, p.spec);
  const std::vector<std::string> v = design::margin_violations(*d.analysis);
  if (!v.empty())
    throw std::invalid_argument(
        fmt::format("isotonic.cadence_design_file = '{}': the design fails its margins: {}",
                    c.isotonic.cadence_design_file, v.front()));
  return d;
}

/// Isotonic (§6.2): the device brakes with m_R = W_r / omega_r (its speed loop saturated at
/// m_lower = -m_R, the base cadence below omega_r), the FES cadence LQG sets the pulse width
/// to hold omega_r. First half W_r = work_rate_W, second half 0 W (the smallest resistance).
WorkRateIsotonicResult run_isotonic(const WorkRateConfig& c, const estimation::PassiveTorqueTable& lut) {
  const WorkRateIsotonic& iso = c.isotonic;
  const design::Design d = cadence_design(c);
  const double Ts = d.plant.Ts_s();
  const int every = std::max(1, static_cast<int>(std::lround(Ts / (1e-3 * c.loop.tick_ms))));
  control::Rst rst(d.rst);
  rst.reset(iso.initial_pulse_width_us, c.cadence_rpm, c.cadence_rpm);
  ErgometerRig rig(rig_settings(c), ergometer_pattern(c.subject, kMuscles));
  rig.start(0.0, c.cadence_rpm);
  const double omega_r = c.cadence_rpm * kRadPerRpm;
  const double half = 0.5 * iso.duration_s;
  const double m_R_high = iso.work_rate_W / omega_r, m_R_low = iso.lower_limit_Nm;
  rig.isotonic(iso.base_cadence_rpm, -m_R_high, 0.0);
  runtime::StepSchedule pw(iso.initial_pulse_width_us);
  WorkRateIsotonicResult r;
  ErgometerPhase phase;
  phase.duration_s = iso.duration_s;
  phase.pulse_width_us = &pw;
  phase.reference_rpm = c.cadence_rpm;
  rig.begin(phase, r.trace);
  long k = 0;
  bool low = false;
  while (rig.tick(r.trace)) {
    if (!low && rig.time_s() >= half) {
      rig.isotonic(iso.base_cadence_rpm, -m_R_low, 0.0);  // 0 W desired: the smallest resistance
      low = true;
    }
    if (++k % every != 0) continue;
    pw = runtime::StepSchedule(rst.step(c.cadence_rpm, rig.estimated_cadence_rpm()));
  }
  r.completed = rig.time_s() >= iso.duration_s - 1e-6;
  r.stop_reason = r.completed ? "end_of_test" : "stopped by the supervision";
  // the last half of the 0 W half: the rider's power that holds omega_r unbraked
  const ErgometerTrace& t = r.trace;
  const double from = half + 0.5 * (iso.duration_s - half);
  double p_true = 0.0, p_est = 0.0, brake = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t.t_s[i] < from) continue;
    const double w = t.cadence_rpm[i] * kRadPerRpm;
    p_true += t.true_cadence_rpm[i] * kRadPerRpm * t.active_torque_Nm[i];
    p_est += w * lut.active_torque_Nm(t.motor_moment_Nm[i], t.angle_deg[i]);
    brake += -w * t.motor_moment_Nm[i];
    ++n;
  }
  r.min_work_rate_W = n > 0 ? p_true / n : 0.0;
  r.min_work_rate_estimated_W = n > 0 ? p_est / n : 0.0;
  r.brake_power_W = n > 0 ? brake / n : 0.0;
  r.mean_cadence_rpm = window_mean(t.t_s, t.cadence_rpm, from, iso.duration_s + 1.0);
  r.pulse_width_us = window_mean(t.t_s, t.pulse_width_us, from, iso.duration_s + 1.0);
  return r;
}

nlohmann::json number_or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

std::optional<double> settled_time(const std::vector<double>& t_s, const std::vector<double>& values,
                                   double fraction) {
  if (values.empty()) return std::nullopt;
  const double final_value = values.back();
  const double band = fraction * std::abs(final_value);
  std::optional<double> from;
  for (std::size_t i = values.size(); i-- > 0;) {
    if (std::abs(values[i] - final_value) > band) break;
    from = t_s[i];
  }
  return from;
}

nlohmann::json WorkRateTestPResult::to_json() const {
  return {{"passive_torque_Nm", passive_torque_Nm},
          {"passive_torque_mean_Nm", passive_torque_mean_Nm},
          {"passive_power_W", passive_power_W}};
}

nlohmann::json WorkRateTestTResult::to_json() const {
  return {{"threshold_us", found ? nlohmann::json(threshold_us) : nlohmann::json(nullptr)},
          {"threshold_us_true", threshold_us_true}};
}

nlohmann::json WorkRateTestTResult::details_to_json() const {
  return {{"static_gain_Nm_per_us", static_gain_Nm_per_us},
          {"pulse_width_us", step_pulse_width_us},
          {"torque_Nm", step_torque_Nm}};
}

nlohmann::json WorkRateWrtResult::to_json() const {
  return {{"gain_estimate_settled_s", number_or_null(gain_estimate_settled_s)},
          {"tracking_rms_error_W", finite_or_null(tracking_rms_error_W)},
          {"pulse_width_us", {{"min", pulse_width_min_us}, {"max", pulse_width_max_us}}},
          {"min_work_rate_W", finite_or_null(min_work_rate_W)},
          {"zero_plateau_work_rate_W", finite_or_null(zero_plateau_work_rate_W)},
          {"time_to_off_s", time_to_off_s}};
}

nlohmann::json WorkRateWrtResult::details_to_json() const {
  nlohmann::json j = to_json();
  j["forgetting_factor"] = forgetting_factor;
  j["final_gain_Nm_per_us"] = final_gain_Nm_per_us;
  j["fatigue"] = {{"pulse_width_first_plateau_us", pulse_width_first_high_us},
                  {"pulse_width_last_plateau_us", pulse_width_last_high_us},
                  {"work_rate_first_plateau_W", work_rate_first_high_W},
                  {"work_rate_last_plateau_W", work_rate_last_high_W}};
  j["max_pulse_width_change_us"] = max_pulse_width_change_us;
  j["zero_plateau_work_rate_estimated_W"] = finite_or_null(zero_plateau_work_rate_estimated_W);
  j["off_revolutions"] = off_revolutions;
  j["redesigns"] = redesigns;
  j["held_designs"] = held_designs;
  j["completed"] = completed;
  j["stop_reason"] = stop_reason;
  return j;
}

nlohmann::json WorkRateIsotonicResult::to_json() const {
  return {{"min_work_rate_W", min_work_rate_W}, {"min_work_rate_estimated_W", min_work_rate_estimated_W},
          {"brake_power_W", brake_power_W},     {"mean_cadence_rpm", mean_cadence_rpm},
          {"pulse_width_us", pulse_width_us},   {"completed", completed},
          {"stop_reason", stop_reason}};
}

nlohmann::json WorkRateResult::to_json() const {
  nlohmann::json j;
  header.add_to(j);
  j["config"] = config;
  j["test_p"] = test_p.to_json();
  j["test_t"] = test_t.to_json();
  j["test_t_static_curve"] = test_t.details_to_json();
  if (!test_wrt.empty()) j["test_wrt"] = test_wrt.front().to_json();
  nlohmann::json cmp = nlohmann::json::array();
  for (const WorkRateWrtResult& w : test_wrt) cmp.push_back(w.details_to_json());
  j["test_wrt_runs"] = cmp;
  if (isotonic) j["isotonic"] = {{"min_work_rate_W", isotonic->min_work_rate_W}};
  if (isotonic) j["isotonic_details"] = isotonic->to_json();
  j["loop_timing"] = loop_timing;
  return j;
}

WorkRateResult run_work_rate(const WorkRateConfig& c) {
  WorkRateResult r;
  r.config = work_rate_config_to_json(c);
  const design::Design motor = motor_design(c);
  estimation::PassiveTorqueTable lut(std::vector<double>(4, 0.0));
  {
    MotorRig m(c, motor);
    r.test_p = run_test_p(c, m, lut);
    r.test_t = run_test_t(c, m, lut);
  }
  if (c.isotonic.run) r.isotonic = run_isotonic(c, lut);
  if (!r.test_t.found) return r;
  for (double lambda : c.test_wrt.forgetting_factors) {
    r.test_wrt.push_back(run_test_wrt(c, motor, lut, r.test_t.threshold_us, lambda,
                                      r.test_wrt.empty() ? &r.loop_timing : nullptr));
  }
  return r;
}

namespace {

SessionOutcome run_session(const SessionRequest& request) {
  WorkRateConfig config = load_work_rate_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  if (request.devices != "sim") {
    throw std::invalid_argument(
        fmt::format("--devices = '{}': the work-rate session runs on the virtual motorised ergometer only "
                    "(--devices sim)",
                    request.devices));
  }
  motor_design(config);  // every input checked before the first test
  if (config.isotonic.run) cadence_design(config);
  std::filesystem::create_directories(request.out_dir);
  SessionLog log(request.out_dir + "/session.log", request.progress);
  log.line(fmt::format("work rate at {} rpm: Tests P, T, WRT (lambda {}), isotonic", config.cadence_rpm,
                       fmt::join(config.test_wrt.forgetting_factors, ", ")));
  WorkRateResult result = run_work_rate(config);
  result.header.command = request.command;
  SessionOutcome out;
  out.summary_path = request.out_dir + "/summary.json";
  log.line(fmt::format("Test P: passive torque mean {:.3f} N m ({:.2f} W at omega_r)",
                       result.test_p.passive_torque_mean_Nm, result.test_p.passive_power_W));
  log.line(fmt::format("Test T: threshold {} us (rider: {:.1f} us)",
                       result.test_t.found ? fmt::format("{:.0f}", result.test_t.threshold_us) : "not found",
                       result.test_t.threshold_us_true));
  for (const WorkRateWrtResult& w : result.test_wrt) {
    log.line(
        fmt::format("Test WRT lambda {}: b^ settled after {} s, rms error {:.2f} W, pulse width "
                    "{:.0f}..{:.0f} us, min {:.2f} W, 0 W plateaus {:.3f} W (stimulation off {:.1f} s after "
                    "the step)",
                    w.forgetting_factor,
                    w.gain_estimate_settled_s ? fmt::format("{:.1f}", *w.gain_estimate_settled_s) : "never",
                    w.tracking_rms_error_W, w.pulse_width_min_us, w.pulse_width_max_us, w.min_work_rate_W,
                    w.zero_plateau_work_rate_W, w.time_to_off_s));
    if (!w.completed) {
      out.exit = SessionExit::trial_stopped;
      out.message = "warning: Test WRT was stopped (" + w.stop_reason + ")";
    }
  }
  if (result.isotonic) {
    const WorkRateIsotonicResult& iso = *result.isotonic;
    log.line(fmt::format(
        "isotonic: at the smallest resistance the rider still delivers {:.2f} W "
        "(estimated {:.2f} W) at {:.1f} rpm, pulse width {:.0f} us",
        iso.min_work_rate_W, iso.min_work_rate_estimated_W, iso.mean_cadence_rpm, iso.pulse_width_us));
    if (!iso.completed) {
      out.exit = SessionExit::trial_stopped;
      out.message = "warning: the isotonic run was stopped (" + iso.stop_reason + ")";
    }
  }
  if (!result.test_t.found) {
    out.exit = SessionExit::trial_stopped;
    out.message = "error: Test T found no threshold (the torque never rose above test_t.rise_torque_Nm)";
  }
  std::filesystem::create_directories(request.out_dir + "/logs");
  for (const WorkRateWrtResult& w : result.test_wrt)
    write_trace_csv(w.trace,
                    request.out_dir + fmt::format("/logs/test_wrt_lambda_{:.2f}.csv", w.forgetting_factor));
  out.document = result.to_json();
  write_summary(out.document, out.summary_path);
  out.report_path = write_work_rate_report(result, request.out_dir, request.plots);
  return out;
}

}  // namespace

SessionDefinition work_rate_session() {
  SessionDefinition d;
  d.name = "work-rate";
  d.description =
      "Work-rate control on the virtual motorised ergometer (thesis 6.4, 6.2): Tests P, T, WRT with the "
      "self-tuning torque controller, and the isotonic comparison";
  d.run = run_session;
  return d;
}

}  // namespace fesctl::sessions
