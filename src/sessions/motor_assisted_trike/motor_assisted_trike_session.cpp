#include "fesctl/sessions/motor_assisted_trike/motor_assisted_trike_session.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/control/motor_assisted_cycling.hpp"
#include "fesctl/runtime/loop_interfaces.hpp"
#include "fesctl/sessions/common/cycling_rig.hpp"
#include "fesctl/sessions/common/session_devices.hpp"
#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/simulation/simulated_world.hpp"

namespace fesctl::sessions {

namespace {

constexpr double kRadPerRpm = 2.0 * std::numbers::pi / 60.0;

/// The two loops as the rig's intensity command: every period the motor torque goes to the
/// auxiliary motor (the virtual cyclist's external torque at the crank), the pulse width to
/// the pattern. The traces are preallocated: pulse_width_us() allocates nothing.
class MotorAssistCommand final : public runtime::IntensityCommand {
 public:
  MotorAssistCommand(control::MotorAssistedCycling& ctl, plants::VirtualCyclist& cyclist,
                     const runtime::StepSchedule* power_W, const runtime::StepSchedule* throttle_us,
                     double duration_s, double Ts_s, double revolution_s)
      : ctl_(ctl), cyclist_(cyclist), power_W_(power_W), throttle_us_(throttle_us) {
    const auto periods = static_cast<std::size_t>(std::ceil(duration_s / Ts_s)) + 8;
    const auto revolutions = static_cast<std::size_t>(std::ceil(2.0 * duration_s / revolution_s)) + 8;
    for (std::vector<double>* v : {&t_.t_s, &t_.cadence_rpm, &t_.reference_rpm, &t_.motor_torque_Nm,
                                   &t_.pulse_width_us, &t_.rider_torque_Nm})
      v->resize(periods);
    for (std::vector<double>* v : {&t_.rev_t_s, &t_.rev_rider_power_W, &t_.rev_reference_W,
                                   &t_.rev_motor_power_W, &t_.rev_pulse_width_us, &t_.rev_cadence_rpm})
      v->resize(revolutions);
  }

  double pulse_width_us(const runtime::CommandInputs& in) noexcept override {
    const double W_r = power_W_ != nullptr ? power_W_->value_at(in.t_s) : 0.0;
    const double throttle = throttle_us_ != nullptr ? throttle_us_->value_at(in.t_s) : -1.0;
    const double held_us = last_pulse_width_us_;
    const control::MotorAssistOutput o =
        ctl_.step(in.reference_rpm, W_r, throttle, in.cadence_rpm, in.angle_rad, in.torque_Nm);
    cyclist_.set_external_torque_Nm(o.motor_torque_Nm);
    const bool closed = motor_power_.add(in.angle_rad, in.cadence_rpm * kRadPerRpm * o.motor_torque_Nm);
    cadence_.add(in.angle_rad, in.cadence_rpm);
    if (n_ < t_.t_s.size()) {
      t_.t_s[n_] = in.t_s;
      t_.cadence_rpm[n_] = in.cadence_rpm;
      t_.reference_rpm[n_] = in.reference_rpm;
      t_.motor_torque_Nm[n_] = o.motor_torque_Nm;
      t_.pulse_width_us[n_] = o.pulse_width_us;
      t_.rider_torque_Nm[n_] = in.torque_Nm;
      ++n_;
    }
    if (o.revolution && closed && r_ < t_.rev_t_s.size()) {
      t_.rev_t_s[r_] = in.t_s;
      t_.rev_rider_power_W[r_] = o.rider_power_W;
      t_.rev_reference_W[r_] = revolution_reference_W_;  // in effect while the revolution ran
      t_.rev_motor_power_W[r_] = motor_power_.mean();
      t_.rev_pulse_width_us[r_] = held_us;
      t_.rev_cadence_rpm[r_] = cadence_.mean();
      ++r_;
    }
    if (o.revolution) revolution_reference_W_ = W_r;
    last_pulse_width_us_ = o.pulse_width_us;
    return o.pulse_width_us;
  }

  TrikeTrace take() {
    for (std::vector<double>* v : {&t_.t_s, &t_.cadence_rpm, &t_.reference_rpm, &t_.motor_torque_Nm,
                                   &t_.pulse_width_us, &t_.rider_torque_Nm})
      v->resize(n_);
    for (std::vector<double>* v : {&t_.rev_t_s, &t_.rev_rider_power_W, &t_.rev_reference_W,
                                   &t_.rev_motor_power_W, &t_.rev_pulse_width_us, &t_.rev_cadence_rpm})
      v->resize(r_);
    return std::move(t_);
  }

 private:
  control::MotorAssistedCycling& ctl_;
  plants::VirtualCyclist& cyclist_;
  const runtime::StepSchedule* power_W_;
  const runtime::StepSchedule* throttle_us_;
  control::RevolutionMean motor_power_, cadence_;
  TrikeTrace t_;
  std::size_t n_ = 0, r_ = 0;
  double revolution_reference_W_ = 0.0, last_pulse_width_us_ = 0.0;
};

control::MotorAssistSettings assist_settings(const MotorAssistedTrikeConfig& c) {
  control::MotorAssistSettings s;
  s.model.inertia_kgm2 = c.motor.inertia_kgm2;
  s.model.damping_Nms = c.motor.damping_Nms;
  s.model.Ts_s = MotorAssistedTrikeConfig::Ts_s;
  s.cadence_rise_time_s = c.motor.cadence_rise_time_s;
  s.min_motor_torque_Nm = c.motor.min_torque_Nm;
  s.max_motor_torque_Nm = c.motor.max_torque_Nm;
  s.reference_cadence_rpm = c.cadence_rpm;
  const TrikePowerPhase& p = c.power;
  s.power.threshold_us = p.threshold_us;
  s.power.max_pulse_width_us = c.max_pulse_width_us;
  s.power.reference_rise_revolutions = p.reference_rise_revolutions;
  s.power.observer_rise_revolutions = p.observer_rise_revolutions;
  s.power.forgetting_factor = p.forgetting_factor;
  s.power.initial_gain_Nm_per_us = p.initial_gain_Nm_per_us;
  s.power.initial_covariance = p.initial_covariance;
  s.power.max_covariance = p.max_covariance;
  s.power.min_gain_Nm_per_us = p.min_gain_Nm_per_us;
  s.power.min_updates = p.min_updates;
  return s;
}

double true_threshold_us(const plants::VirtualSubject& s) {
  double best = std::numeric_limits<double>::infinity();
  for (const stim::ChannelSettings& ch : s.pattern.channels)
    for (const plants::MuscleParameters& m : s.cyclist.muscles)
      if (m.channel == ch.channel && ch.current_mA > 0.0)
        best = std::min(best, m.threshold_charge_nC / ch.current_mA);  // nC / mA = us
  return best;
}

TrikePhaseRun run_phase(CyclingRig& rig, plants::VirtualCyclist& cyclist, control::MotorAssistedCycling& ctl,
                        const MotorAssistedTrikeConfig& c, const std::string& name,
                        const runtime::StepSchedule* power_W, const runtime::StepSchedule* throttle_us,
                        const runtime::StepSchedule& resistance, double duration_s) {
  const double steady_Nm = c.motor.damping_Nms * c.cadence_rpm * kRadPerRpm;  // d ω_r of the design model
  ctl.reset(steady_Nm, c.cadence_rpm);  // bumpless: the motor starts at the model's steady torque
  cyclist.set_external_torque_Nm(steady_Nm);
  MotorAssistCommand command(ctl, cyclist, power_W, throttle_us, duration_s, MotorAssistedTrikeConfig::Ts_s,
                             c.revolution_s());
  const TrialRecord rec =
      rig.run_trial(name, command, runtime::StepSchedule(c.cadence_rpm), resistance, duration_s);
  cyclist.set_external_torque_Nm(0.0);
  TrikePhaseRun r;
  r.completed = rec.loop.completed();
  r.stop_reason = r.completed ? "end_of_trial" : runtime::to_string(rec.loop.stop_reason);
  r.trace = command.take();
  return r;
}

struct Stats {
  double sum = 0.0, sum_sq_err = 0.0;
  int n = 0;
  void add(double v, double ref) {
    sum += v;
    sum_sq_err += (v - ref) * (v - ref);
    ++n;
  }
  double mean() const { return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN(); }
  double rms() const { return n > 0 ? std::sqrt(sum_sq_err / n) : std::numeric_limits<double>::quiet_NaN(); }
};

void analyse_power(const MotorAssistedTrikeConfig& c, MotorAssistedTrikeResult& r) {
  const TrikeTrace& t = r.power_run.trace;
  const double rev = c.revolution_s();
  // cadence, from the second revolution on (the motor loop starts at the model's steady torque)
  Stats cad;
  double worst = 0.0;
  for (std::size_t i = 0; i < t.t_s.size(); ++i) {
    if (t.t_s[i] < 2.0 * rev) continue;
    cad.add(t.cadence_rpm[i], t.reference_rpm[i]);
    worst = std::max(worst, std::abs(t.cadence_rpm[i] - t.reference_rpm[i]));
  }
  r.cadence.reference_rpm = c.cadence_rpm;
  r.cadence.mean_rpm = cad.mean();
  r.cadence.rms_error_rpm = cad.rms();
  r.cadence.max_abs_error_rpm = worst;
  // plateaus: between the reference's steps and the load step
  std::set<double> edges{0.0, c.power.duration_s};
  for (double s : c.power.step_times_s) edges.insert(s);
  if (c.power.load_step_s > 0.0) edges.insert(c.power.load_step_s);
  const runtime::StepSchedule ref = c.power_reference();
  const runtime::StepSchedule load = c.resistance_factor();
  Stats all, motor_all;
  for (double v : t.rev_motor_power_W) motor_all.add(v, 0.0);
  r.motor_power_W = motor_all.mean();
  for (auto it = edges.begin(); std::next(it) != edges.end(); ++it) {
    TrikePowerPlateau p;
    p.from_s = *it;
    p.to_s = *std::next(it);
    p.reference_W = ref.value_at(p.from_s);
    p.resistance_factor = load.value_at(p.from_s);
    Stats w, m, u;
    for (std::size_t i = 0; i < t.rev_t_s.size(); ++i) {
      const double start = t.rev_t_s[i] - rev;  // the revolution's start
      if (start < p.from_s + c.power.settle_revolutions * rev || t.rev_t_s[i] > p.to_s) continue;
      w.add(t.rev_rider_power_W[i], p.reference_W);
      all.add(t.rev_rider_power_W[i], p.reference_W);
      m.add(t.rev_motor_power_W[i], 0.0);
      u.add(t.rev_pulse_width_us[i], 0.0);
    }
    if (w.n == 0) continue;  // too short to settle
    p.mean_W = w.mean();
    p.rms_error_W = w.rms();
    p.motor_power_W = m.mean();
    p.pulse_width_us = u.mean();
    r.rider_power.plateaus.push_back(p);
  }
  r.rider_power.rms_error_W = all.rms();
}

void analyse_throttle(const MotorAssistedTrikeConfig& c, MotorAssistedTrikeResult& r) {
  const TrikeTrace& t = r.throttle_run->trace;
  const std::size_t n = c.throttle.pulse_width_us.size();
  const double part = c.throttle.duration_s / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    TrikeThrottleSetting s;
    s.pulse_width_us = c.throttle.pulse_width_us[k];
    const double from = (static_cast<double>(k) + 0.5) * part, to = (static_cast<double>(k) + 1.0) * part;
    Stats w, m, v;
    for (std::size_t i = 0; i < t.rev_t_s.size(); ++i) {
      if (t.rev_t_s[i] - c.revolution_s() < from || t.rev_t_s[i] > to) continue;
      w.add(t.rev_rider_power_W[i], 0.0);
      m.add(t.rev_motor_power_W[i], 0.0);
      v.add(t.rev_cadence_rpm[i], 0.0);
    }
    s.rider_power_W = w.mean();
    s.rider_torque_Nm = s.rider_power_W / (c.cadence_rpm * kRadPerRpm);  // (6.2) at ω_r
    s.motor_power_W = m.mean();
    s.cadence_mean_rpm = v.mean();
    r.throttle.push_back(s);
  }
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json TrikeCadenceResult::to_json() const {
  return {{"reference_rpm", reference_rpm},
          {"mean_rpm", finite_or_null(mean_rpm)},
          {"rms_error_rpm", finite_or_null(rms_error_rpm)},
          {"max_abs_error_rpm", max_abs_error_rpm}};
}

nlohmann::json TrikePowerPlateau::to_json() const {
  return {{"from_s", from_s},
          {"to_s", to_s},
          {"reference_W", reference_W},
          {"mean_W", mean_W},
          {"rms_error_W", rms_error_W},
          {"motor_power_W", motor_power_W},
          {"pulse_width_us", pulse_width_us},
          {"resistance_factor", resistance_factor}};
}

nlohmann::json TrikeRiderPowerResult::to_json() const {
  nlohmann::json p = nlohmann::json::array();
  for (const TrikePowerPlateau& x : plateaus) p.push_back(x.to_json());
  return {{"rms_error_W", finite_or_null(rms_error_W)}, {"plateaus", p}};
}

nlohmann::json TrikeThrottleSetting::to_json() const {
  return {{"pulse_width_us", pulse_width_us},
          {"rider_power_W", finite_or_null(rider_power_W)},
          {"rider_torque_Nm", finite_or_null(rider_torque_Nm)},
          {"motor_power_W", finite_or_null(motor_power_W)},
          {"cadence_mean_rpm", finite_or_null(cadence_mean_rpm)}};
}

nlohmann::json MotorAssistedTrikeResult::to_json() const {
  nlohmann::json j;
  header.add_to(j);
  j["config"] = config;
  j["threshold_us_true"] = threshold_us_true;
  j["cadence"] = cadence.to_json();
  j["rider_power"] = rider_power.to_json();
  j["motor_power_W"] = finite_or_null(motor_power_W);
  j["power_loop"] = {{"threshold_us", threshold_us},
                     {"threshold_source", threshold_source},
                     {"initial_gain_Nm_per_us", initial_gain_Nm_per_us},
                     {"final_gain_Nm_per_us", final_gain_Nm_per_us},
                     {"redesigns", redesigns},
                     {"held_designs", held_designs},
                     {"off_revolutions", off_revolutions},
                     {"completed", power_run.completed},
                     {"stop_reason", power_run.stop_reason}};
  if (throttle_run) {
    nlohmann::json s = nlohmann::json::array();
    for (const TrikeThrottleSetting& x : throttle) s.push_back(x.to_json());
    j["throttle"] = {
        {"settings", s}, {"completed", throttle_run->completed}, {"stop_reason", throttle_run->stop_reason}};
  }
  return j;
}

MotorAssistedTrikeResult run_motor_assisted_trike(const MotorAssistedTrikeConfig& c,
                                                  const std::string& log_dir) {
  c.validate();
  MotorAssistedTrikeResult r;
  r.config = motor_assisted_trike_config_to_json(c);
  control::MotorAssistedCycling ctl(assist_settings(c));  // checks the loops before anything moves
  SessionDevices devices = simulated_cycling_devices(c.subject, c.seed);
  r.threshold_us_true = true_threshold_us(*devices.subject);
  CyclingRigSettings rs;
  rs.Ts_s = MotorAssistedTrikeConfig::Ts_s;
  rs.stimulation_frequency_Hz = 1.0 / MotorAssistedTrikeConfig::Ts_s;
  rs.safety.max_pulse_width_us = c.max_pulse_width_us;
  rs.safety.max_cadence_rpm = c.max_cadence_rpm;
  rs.initial_cadence_rpm = c.cadence_rpm;  // the motor brings the trike up to speed
  rs.nominal_resistance = devices.subject->cyclist.nominal_resistance_Nms;
  std::filesystem::create_directories(log_dir);
  CyclingRig rig(devices, devices.subject->pattern, rs, log_dir);
  plants::VirtualCyclist& cyclist = devices.world->cyclist();
  if (c.throttle.run) {
    const runtime::StepSchedule throttle = c.throttle_schedule();
    r.throttle_run = run_phase(rig, cyclist, ctl, c, "throttle", nullptr, &throttle,
                               runtime::StepSchedule(1.0), c.throttle.duration_s);
    analyse_throttle(c, r);
  }
  // u_thr and b^(0): the throttle settings' static curve, fitted like Test T (6.6)
  control::MotorAssistSettings ps = assist_settings(c);
  r.threshold_source = "file";
  if (c.power.from_throttle && r.throttle.size() >= 2) {
    double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    for (const TrikeThrottleSetting& t : r.throttle) {
      if (!std::isfinite(t.rider_torque_Nm) || !(t.rider_torque_Nm > 0.0)) continue;
      n += 1.0;
      sx += t.pulse_width_us;
      sy += t.rider_torque_Nm;
      sxx += t.pulse_width_us * t.pulse_width_us;
      sxy += t.pulse_width_us * t.rider_torque_Nm;
    }
    const double det = n * sxx - sx * sx;
    if (n >= 2.0 && det > 0.0) {
      const double slope = (n * sxy - sx * sy) / det;
      const double zero_us = (sx - sy / slope) / n;  // where the line crosses 0 N m
      if (slope > ps.power.min_gain_Nm_per_us && zero_us >= 0.0 && zero_us < c.max_pulse_width_us) {
        ps.power.threshold_us = zero_us;
        ps.power.initial_gain_Nm_per_us = slope;
        r.threshold_source = "throttle";
      }
    }
  }
  r.threshold_us = ps.power.threshold_us;
  r.initial_gain_Nm_per_us = ps.power.initial_gain_Nm_per_us;
  control::MotorAssistedCycling power_ctl(ps);
  const runtime::StepSchedule power = c.power_reference();
  r.power_run = run_phase(rig, cyclist, power_ctl, c, "power", &power, nullptr, c.resistance_factor(),
                          c.power.duration_s);
  r.final_gain_Nm_per_us = power_ctl.power_loop().gain_estimate();
  r.redesigns = power_ctl.power_loop().redesigns();
  r.held_designs = power_ctl.power_loop().held_designs();
  r.off_revolutions = power_ctl.power_loop().off_revolutions();
  analyse_power(c, r);
  return r;
}

namespace {

SessionOutcome run_session(const SessionRequest& request) {
  MotorAssistedTrikeConfig config = load_motor_assisted_trike_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  if (request.devices != "sim") {
    throw std::invalid_argument(fmt::format(
        "--devices = '{}': the motor-assisted trike session runs on the virtual trike only (--devices sim)",
        request.devices));
  }
  control::MotorAssistedCycling check(assist_settings(config));  // every input checked before the trike moves
  std::filesystem::create_directories(request.out_dir);
  SessionLog log(request.out_dir + "/session.log", request.progress);
  log.line(fmt::format("motor-assisted trike at {} rpm: throttle phase {}, power phase {} s",
                       config.cadence_rpm,
                       config.throttle.run ? fmt::format("{} s", config.throttle.duration_s) : "off",
                       config.power.duration_s));
  MotorAssistedTrikeResult result = run_motor_assisted_trike(config, request.out_dir + "/logs");
  result.header.command = request.command;
  SessionOutcome out;
  out.summary_path = request.out_dir + "/summary.json";
  for (const TrikeThrottleSetting& s : result.throttle)
    log.line(fmt::format("throttle {:.0f} us: rider {:.2f} W, motor {:.2f} W, {:.1f} rpm", s.pulse_width_us,
                         s.rider_power_W, s.motor_power_W, s.cadence_mean_rpm));
  log.line(fmt::format(
      "power loop: u_thr {:.1f} us, b^(0) {:.4f} N m/us from the {} (rider's threshold {:.1f} us)",
      result.threshold_us, result.initial_gain_Nm_per_us, result.threshold_source, result.threshold_us_true));
  log.line(
      fmt::format("power phase: cadence {:.2f} rpm (rms error {:.3f} rpm, worst {:.2f} rpm), rider power rms "
                  "error {:.2f} W, motor {:.2f} W on average",
                  result.cadence.mean_rpm, result.cadence.rms_error_rpm, result.cadence.max_abs_error_rpm,
                  result.rider_power.rms_error_W, result.motor_power_W));
  for (const TrikePowerPlateau& p : result.rider_power.plateaus)
    log.line(
        fmt::format("  {:5.0f}..{:5.0f} s: W_r {:5.1f} W, rider {:6.2f} W (rms {:.2f}), motor {:6.2f} W, "
                    "{:.0f} us, load x{:.1f}",
                    p.from_s, p.to_s, p.reference_W, p.mean_W, p.rms_error_W, p.motor_power_W,
                    p.pulse_width_us, p.resistance_factor));
  if (result.throttle_run && !result.throttle_run->completed) {
    out.exit = SessionExit::trial_stopped;
    out.message = "warning: the throttle phase was stopped (" + result.throttle_run->stop_reason + ")";
  }
  if (!result.power_run.completed) {
    out.exit = SessionExit::trial_stopped;
    out.message = "warning: the power phase was stopped (" + result.power_run.stop_reason + ")";
  }
  out.document = result.to_json();
  write_summary(out.document, out.summary_path);
  out.report_path = write_motor_assisted_trike_report(result, request.out_dir, request.plots);
  return out;
}

}  // namespace

SessionDefinition motor_assisted_trike_session() {
  SessionDefinition d;
  d.name = "motor-assisted-trike";
  d.description =
      "Motor-assisted FES cycling on the virtual trike (thesis 4.4.2, Figs. 4.9, 4.11): the motor holds the "
      "cadence, "
      "the stimulation the rider's power (or the throttle sets it)";
  d.run = run_session;
  return d;
}

}  // namespace fesctl::sessions
