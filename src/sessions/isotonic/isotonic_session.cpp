#include "fesctl/sessions/isotonic/isotonic_session.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/control/rst.hpp"
#include "fesctl/devices/channel_list_timing.hpp"
#include "fesctl/devices/device_spec.hpp"
#include "fesctl/runtime/loop_interfaces.hpp"
#include "fesctl/runtime/rst_command.hpp"
#include "fesctl/sessions/common/cycling_rig.hpp"
#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/sessions/isotonic/isotonic_report.hpp"
#include "fesctl/stim/crank_angle.hpp"
#include "fesctl/stim/pattern_file.hpp"

namespace fesctl::sessions {

namespace {

using nlohmann::json;

// The loop's timing on a wall clock: whether it got real-time priority (and if not, that
// it ran with normal scheduling), tick lateness, missed ticks, log rows dropped.
std::string timing_text(const TrialTiming& t) {
  return fmt::format(
      "      loop: {}; tick lateness p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us; {} missed ticks; {} log "
      "rows dropped",
      t.loop_realtime ? "SCHED_FIFO" : "SCHED_FIFO not permitted, normal scheduling", t.tick_lateness_p50_us,
      t.tick_lateness_p99_us, t.tick_lateness_max_us, t.missed_ticks, t.log_rows_dropped);
}

std::string stop_text(const TrialRecord& r) {
  const std::string spin = r.spun_up ? "" : fmt::format(" (the motor had not brought the crank up to speed in {:.1f} s)", r.spin_up_s);
  if (r.loop.completed()) return "completed" + spin;
  std::string detail;  // what the device said, e.g. why the stimulator latched its fault
  for (const runtime::StopEvent& e : r.loop.stop_events) {
    if (e.reason == r.loop.stop_reason && !e.detail().empty()) detail = fmt::format(" ({})", e.detail());
  }
  return fmt::format("STOPPED at {:.2f} s: {}{}{}", r.loop.stop_time_s,
                     runtime::to_string(r.loop.stop_reason), detail, spin);
}

double mean_of(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return x.empty() ? 0.0 : s / static_cast<double>(x.size());
}

/// Pulse width that holds the reference r0 at the end of Test PRBS, by the model gain: a
/// bumpless start of the closed loop (the controller state is filled with this steady state).
double steady_pulse_width(const IdentificationResult& id, const IsotonicConfig& config, double r0) {
  const std::size_t n = id.u_us.size();
  double u_mean = 0.0, y_mean = 0.0;
  const std::size_t tail = std::min<std::size_t>(n, static_cast<std::size_t>(10.0 / config.Ts_s()));
  for (std::size_t k = n - tail; k < n; ++k) {
    u_mean += id.u_us[k];
    y_mean += id.y_rpm[k];
  }
  u_mean /= static_cast<double>(tail);
  y_mean /= static_cast<double>(tail);
  const double u0 = u_mean + (r0 - y_mean) / id.dc_gain_rpm_per_us;
  return std::clamp(u0, 0.0, config.safety.max_pulse_width_us);
}

/// A closed-loop trial with controller c, started bumplessly at u0 with reference r0.
TrialRecord run_closed_loop(CyclingRig& rig, const std::string& name, const CadenceController& c, double u0, double r0,
                            const runtime::StepSchedule& reference, const runtime::StepSchedule& resistance,
                            double duration_s) {
  control::Rst rst(c.design.rst);
  rst.reset(u0, r0, r0);
  runtime::RstCommand command(rst);
  return rig.run_trial(name, command, reference, resistance, duration_s);
}

std::string controller_line(const CadenceController& c) {
  return fmt::format("      {}: gain margin {:.2f}, phase margin {:.1f} deg, max|S| {:.2f}, |S(w_d)| {:.3f}, |W(w_d)| {:.2e} -> {}",
                     c.with_sd ? "with S_d   " : "without S_d", c.margins.gain, c.margins.phase_deg, c.margins.max_sensitivity,
                     c.S_at_omega_d, c.W_at_omega_d, c.accepted ? "accepted" : "REFUSED: " + c.refusal);
}

}  // namespace

stim::PatternSettings session_pattern(const IsotonicConfig& config, const stim::PatternSettings* subject_pattern) {
  stim::PatternSettings p;
  if (!config.stimulation.channels.empty()) {
    for (std::size_t i = 0; i < config.stimulation.channels.size(); ++i) {
      const ChannelSetting& c = config.stimulation.channels[i];
      stim::ChannelSettings s;
      s.name = c.muscle;
      if (!stim::muscle_from_name(c.muscle, s.muscle, s.side)) {
        s.muscle = stim::MuscleGroup::other;
        s.side = stim::Side::right;
      }
      s.channel = static_cast<int>(i);
      s.start_rad = stim::wrap_angle(stim::deg_to_rad(c.start_deg));
      s.stop_rad = stim::wrap_angle(stim::deg_to_rad(c.stop_deg));
      s.current_mA = c.current_mA;
      s.latency_s = config.stimulation.latency_ms / 1000.0;
      s.limits.max_current_mA = config.safety.max_current_mA;
      s.limits.max_pulse_width_us = config.safety.max_pulse_width_us;
      s.limits.max_frequency_Hz = config.safety.max_frequency_Hz;
      p.channels.push_back(s);
    }
  } else if (subject_pattern != nullptr) {
    p = *subject_pattern;
    for (stim::ChannelSettings& s : p.channels) {
      s.limits.max_current_mA = std::min(s.limits.max_current_mA, config.safety.max_current_mA);
      s.limits.max_pulse_width_us = std::min(s.limits.max_pulse_width_us, config.safety.max_pulse_width_us);
    }
  } else {
    throw std::invalid_argument(
        "stimulation.channel: no channels given, and only a virtual subject brings its own pattern");
  }
  p.decision_period_s = config.Ts_s();
  p.stimulation_period_decisions = 1;
  p.validate();
  return p;
}

std::vector<devices::StimulationLimit> stimulation_limits(const IsotonicConfig& config) {
  using Q = devices::StimulationLimit::Quantity;
  std::vector<devices::StimulationLimit> limits{
      {"safety.max_current_mA", config.safety.max_current_mA, Q::current_mA},
      {"safety.max_pulse_width_us", config.safety.max_pulse_width_us, Q::pulse_width_us},
      {"safety.max_frequency_Hz", config.safety.max_frequency_Hz, Q::frequency_Hz},
      {"stimulation.frequency_Hz", config.stimulation.frequency_Hz, Q::frequency_Hz},
      {"stimulation.channel (entries)", static_cast<double>(config.stimulation.channels.size()),
       Q::channel_count}};
  for (std::size_t i = 0; i < config.stimulation.channels.size(); ++i) {
    limits.push_back({fmt::format("stimulation.channel[{}].current_mA", i + 1),
                      config.stimulation.channels[i].current_mA, Q::current_mA});
  }
  return limits;
}

SessionDevices open_isotonic_devices(const IsotonicConfig& config, const std::string& spec_text) {
  config.validate();
  const devices::DeviceSpec spec = devices::parse_device_spec(spec_text);
  if (spec.kind == devices::DeviceKind::sim) return simulated_cycling_devices(config.subject, config.seed);
  // Everything that can be checked without hardware is checked before a port is opened.
  if (config.stimulation.channels.empty()) {
    throw std::invalid_argument(fmt::format(
        "--devices {}: stimulation.channel entries are required with hardware (only a virtual subject brings its own pattern)",
        spec_text));
  }
  require_stimulator_and_crank(spec, spec_text);
  const stim::PatternSettings checked = session_pattern(config, nullptr);
  StimulationRequest stimulation;  // checked against the device by open_hardware_devices
  stimulation.limits = stimulation_limits(config);
  // (5.30)-(5.31) for the session's channels, as the driver's start() will check them
  stimulation.channel_list = channel_list_config(checked, config.stimulation.frequency_Hz);
  if (config.initial_cadence_rpm > devices::kMotomedMaxSpeed_rpm) {
    throw std::invalid_argument(fmt::format(
        "initial_cadence_rpm = {}: the MOTOmed's motor brings the crank up to speed, at most {} rpm",
        config.initial_cadence_rpm, devices::kMotomedMaxSpeed_rpm));
  }
  return open_hardware_devices(spec, spec_text, stimulation);
}

CyclingRig isotonic_rig(const IsotonicConfig& config, SessionDevices& devices, const std::string& log_dir,
                        const std::atomic<bool>* stop_flag) {
  config.validate();
  CyclingRigSettings rs;
  rs.Ts_s = config.Ts_s();
  rs.stimulation_frequency_Hz = config.stimulation.frequency_Hz;
  rs.safety = config.safety;
  rs.initial_cadence_rpm = config.initial_cadence_rpm;
  rs.spin_up_timeout_s = config.spin_up_timeout_s;
  rs.nominal_resistance =
      config.nominal_resistance.value_or(devices.subject ? devices.subject->cyclist.nominal_resistance_Nms : 1.0);
  return CyclingRig(devices, session_pattern(config, devices.subject ? &devices.subject->pattern : nullptr), rs, log_dir,
                    stop_flag);
}

json TrialTiming::to_json() const {
  json j = {{"ticks", ticks},
            {"tick_compute_mean_us", tick_compute_mean_us},
            {"tick_compute_max_us", tick_compute_max_us},
            {"overruns", overruns},
            {"tick_lateness_p50_us", tick_lateness_p50_us},
            {"tick_lateness_p99_us", tick_lateness_p99_us},
            {"tick_lateness_max_us", tick_lateness_max_us},
            {"missed_ticks", missed_ticks},
            {"loop_realtime", loop_realtime},
            {"log_rows_dropped", log_rows_dropped},
            {"wall_time_s", wall_time_s},
            {"speed_vs_real_time", speed_vs_real_time}};
  if (spin_up) {
    j["spin_up_s"] = spin_up->first;
    j["spun_up"] = spin_up->second;
  }
  return j;
}

TrialTiming trial_timing(const TrialRecord& r) {
  const runtime::TimingStatistics& t = r.loop.timing;
  TrialTiming timing;
  timing.ticks = r.loop.ticks;
  timing.tick_compute_mean_us = t.compute_s().mean * 1e6;
  timing.tick_compute_max_us = t.compute_s().max * 1e6;
  timing.overruns = static_cast<long>(t.overruns());
  timing.tick_lateness_p50_us = t.lateness_p50_s() * 1e6;
  timing.tick_lateness_p99_us = t.lateness_p99_s() * 1e6;
  timing.tick_lateness_max_us = t.lateness_s().max * 1e6;
  timing.missed_ticks = t.missed_ticks();
  timing.loop_realtime = r.loop.realtime;
  timing.log_rows_dropped = r.log_rows_dropped;
  timing.wall_time_s = r.wall_time_s;
  timing.speed_vs_real_time = r.wall_time_s > 0 ? r.loop.duration_s / r.wall_time_s : 0.0;
  if (r.spin_up_s > 0.0) timing.spin_up = std::make_pair(r.spin_up_s, r.spun_up);  // the motor spun the crank up first
  return timing;
}

std::vector<std::pair<std::string, std::string>> IsotonicSummary::stop_reasons() const {
  std::vector<std::pair<std::string, std::string>> out{{"prbs", prbs.stop_reason}};
  if (ct) out.emplace_back("ct", ct->outcome.stop_reason);
  if (dr) out.emplace_back("dr", dr->outcome.stop_reason);
  if (ct_without_sd) out.emplace_back("ct_without_sd", ct_without_sd->outcome.stop_reason);
  if (dr_without_sd) out.emplace_back("dr_without_sd", dr_without_sd->outcome.stop_reason);
  return out;
}

json IsotonicSummary::to_json() const {
  json j;
  header.add_to(j);
  j["subject"] = subject;
  j["devices"] = devices;
  j["link_latency_s"] = link_latency_s;
  j["seed"] = seed;
  j["Ts_s"] = Ts_s;
  j["config"] = isotonic_config_to_json(config);
  j["prbs"] = prbs.to_json();
  if (model) j["model"] = model->to_json();
  if (with_sd) {
    j["controller"]["with_sd"] = with_sd->to_json();
    if (without_sd) j["controller"]["without_sd"] = without_sd->to_json();
    j["margins"] = with_sd->margins_json();
  }
  if (ct) j["ct"] = ct->to_json();
  if (dr) j["dr"] = dr->to_json();
  if (ct_without_sd) j["ct_without_sd"] = ct_without_sd->to_json();
  if (dr_without_sd) j["dr_without_sd"] = dr_without_sd->to_json();
  if (ripple_evaluated) {
    json ripple;
    ripple["omega_d_rad_s"] = with_sd->omega_d_rad_s;
    if (ripple_with_sd) ripple["with_sd"] = ripple_with_sd->to_json();
    if (ripple_without_sd) ripple["without_sd"] = ripple_without_sd->to_json();
    j["ripple"] = ripple;
  }
  json stops = json::object();
  for (const auto& [trial, reason] : stop_reasons()) stops[trial] = reason;
  j["stop_reasons"] = stops;
  j["model_accepted"] = model_accepted;
  j["design_accepted"] = design_accepted;
  j["stages"] = stages.to_json();
  j["all_tests_completed"] = all_trials_completed && stages.all_tests_completed();
  if (simulation) {
    j["simulation"] = {{"mean_muscle_fitness_at_end", simulation->mean_muscle_fitness_at_end},
                       {"simulated_time_s", simulation->simulated_time_s}};
  }
  json t = json::object();
  for (const auto& [trial, timing_of_trial] : timing) t[trial] = timing_of_trial.to_json();
  j["timing"] = t;
  return j;
}

IsotonicSessionResult run_isotonic_session(IsotonicConfig config, SessionDevices& devices,
                                           const IsotonicSessionOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("--out: an output directory is required");
  config.validate();
  namespace fs = std::filesystem;
  const std::string out = options.out_dir;
  const std::string logs = out + "/logs", plots = out + "/plots";
  fs::create_directories(logs);
  fs::create_directories(plots);

  IsotonicSessionResult result;
  result.log_path = out + "/session.log";
  result.summary_path = out + "/summary.json";
  result.report_path = out + "/report.html";
  SessionLog log(result.log_path, options.progress);
  const double Ts = config.Ts_s();

  log.line(fmt::format("fesctl session isotonic-cadence: subject {}, devices {}, seed {}, Ts = {} s", config.subject,
                       devices.spec, config.seed, Ts));
  // Every check on configuration and devices happens before any stimulation.
  CyclingRig rig = isotonic_rig(config, devices, logs, options.stop_flag);
  const auto operator_stopped = [&] { return options.stop_flag != nullptr && options.stop_flag->load(); };
  log.line(fmt::format("  stimulation: {} channels, {} Hz; nominal resistance {:.3g}", rig.pattern_settings().channels.size(),
                       config.stimulation.frequency_Hz, rig.nominal_resistance()));
  if (!rig.simulated()) {
    log.line(fmt::format("  link latency {:.1f} ms (sample age + next channel-list pass) added to the pattern latency",
                         rig.link_latency_s() * 1e3));
  }

  IsotonicSummary& summary = result.summary;
  IsotonicTrials& trials = result.trials;
  summary.header.command = options.command;
  summary.subject = config.subject;
  summary.devices = devices.spec;
  summary.link_latency_s = rig.link_latency_s();
  summary.seed = config.seed;
  summary.Ts_s = Ts;
  summary.config = config;
  // Every planned stage is recorded; what is not reached keeps the reason given here.
  SessionStages& stages = summary.stages;
  const std::vector<std::pair<std::string, bool>> planned = [&] {
    // both designs come before the tests: "not run from ct on" leaves the designs' records
    std::vector<std::pair<std::string, bool>> p{{"prbs", true}, {"identification", false}, {"design", false}};
    if (config.compare_without_sd) p.emplace_back("design_without_sd", false);
    p.emplace_back("ct", true);
    p.emplace_back("dr", true);
    if (config.compare_without_sd) {
      p.emplace_back("ct_without_sd", true);
      p.emplace_back("dr_without_sd", true);
    }
    return p;
  }();
  const auto not_run_from = [&](const std::string& first, const std::string& why) {
    bool from = false;
    for (const auto& [stage, is_test] : planned) {
      from = from || stage == first;
      if (from) stages.not_run(stage, is_test, why);
    }
  };
  const auto trial_stage = [&](const std::string& stage, const TrialRecord& r) {
    stages.record(stage, true, r.loop.completed() ? StageStatus::completed : StageStatus::stopped,
                  r.loop.completed() ? "" : stop_text(r));
  };
  not_run_from("prbs", "the session ended before it");
  const auto finish = [&] {
    result.prbs_stop_reason = summary.prbs.stop_reason;
    result.model_accepted = summary.model_accepted;
    result.design_accepted = summary.design_accepted;
    result.all_trials_completed = summary.all_trials_completed;
    result.document = summary.to_json();
    write_summary(result.document, result.summary_path);
    log.line("      report: rendering plots and HTML");
    write_isotonic_report(summary, trials, config, out, options.plots);
    log.line(fmt::format("summary: {}", result.summary_path));
    log.line(fmt::format("report:  {}", result.report_path));
    return result;
  };

  // 1. Test PRBS
  log.line(fmt::format("[1/6] Test PRBS: {:.0f} s open loop, {:.0f} +- {:.0f} us, {} samples per bit, resistance {}",
                       config.prbs.duration_s, config.prbs.mean_us, config.prbs.amplitude_us, config.prbs.bit_samples,
                       config.prbs.resistance));
  runtime::SequenceCommand prbs_command(prbs_pulse_widths_us(config), Ts);
  trials.prbs = rig.run_trial("prbs", prbs_command, runtime::StepSchedule(0.0), runtime::StepSchedule(config.prbs.resistance),
                              config.prbs.duration_s);
  summary.prbs = trial_outcome(trials.prbs);
  trial_stage("prbs", trials.prbs);
  summary.timing.emplace_back("prbs", trial_timing(trials.prbs));
  if (!rig.simulated()) log.line(timing_text(summary.timing.back().second));
  log.line(fmt::format("      {} ({:.2f} s wall), mean cadence {:.1f} rpm", stop_text(trials.prbs), trials.prbs.wall_time_s,
                       mean_of(trials.prbs.cadence_rpm)));

  // 2. identification
  log.line("[2/6] identification: linear detrend, nk by correlation, deg F compared");
  if (operator_stopped() || !trials.prbs.loop.completed()) {
    // Nothing to identify from: write what there is and stop.
    log.line(fmt::format("      Test PRBS did not complete ({}): session ended", stop_text(trials.prbs)));
    not_run_from("identification",
                 operator_stopped() ? "operator stop" : "Test PRBS was stopped: nothing to identify");
    return finish();
  }
  result.prbs_completed = true;
  const IdentificationResult& id = summary.model.emplace(identify_cadence_model(trials.prbs, config));
  for (const CandidateModel& c : id.candidates) {
    log.line(fmt::format("      deg F = {}: fit {:.1f} % (validation), {:.1f} % (estimation){}", c.den_degree,
                         c.fit_validation_percent, c.fit_estimation_percent, &c == &id.candidates[id.chosen] ? "  <- chosen" : ""));
  }
  log.line(fmt::format("      nk = {} by {}", id.nk, id.nk_method));
  log.line(fmt::format("      model: q^-{} {} / ({}), DC gain {:.3f} rpm/us, time constant {:.2f} s, rise time {:.2f} s", id.nk,
                       id.plant.B().to_string(), id.plant.A().to_string(), id.dc_gain_rpm_per_us, id.time_constant_s,
                       id.rise_time_s));
  summary.model_accepted = id.acceptance.accepted;
  if (!id.acceptance.accepted) {
    // No controller is designed on a model that did not converge or does not fit.
    result.model_refusal = id.acceptance.refusal;
    log.line("      REFUSED: " + id.acceptance.refusal + "; no design, no closed-loop test");
    stages.record("identification", false, StageStatus::refused, id.acceptance.refusal);
    not_run_from("design", "the identified model was refused");
    summary.all_trials_completed = trials.prbs.loop.completed();
    return finish();
  }
  stages.completed("identification", false);

  // 3. design
  log.line(fmt::format("[3/6] LQG design: rho = {}, t_obs = {} s, t_rF = {} s, R_d = Delta, S_d at {} rpm ({:.2f} rad/s)",
                       config.design.rho, config.design.t_obs_s, config.design.t_rF_s, config.design.sd_cadence_rpm,
                       config.design.sd_cadence_rpm * 2.0 * M_PI / 60.0));
  const CadenceController& ctl = summary.with_sd.emplace(design_cadence_controller(id.plant, config, true));
  if (config.compare_without_sd) summary.without_sd.emplace(design_cadence_controller(id.plant, config, false));
  log.line(controller_line(ctl));
  if (summary.without_sd) log.line(controller_line(*summary.without_sd));
  summary.design_accepted = ctl.accepted;
  result.design_refusal = ctl.refusal;
  if (ctl.accepted) {
    stages.completed("design", false);
  } else {
    stages.record("design", false, StageStatus::refused, ctl.refusal);
    not_run_from("ct", "the design with S_d was refused");
  }
  if (summary.without_sd) {
    if (summary.without_sd->accepted) {
      stages.completed("design_without_sd", false);
    } else {
      stages.record("design_without_sd", false, StageStatus::refused, summary.without_sd->refusal);
      stages.not_run("ct_without_sd", true, "the design without S_d was refused");
      stages.not_run("dr_without_sd", true, "the design without S_d was refused");
    }
  }

  bool all_completed = trials.prbs.loop.completed();
  if (ctl.accepted) {
    summary.ripple_evaluated = true;
    const double r0 = config.ct.reference_rpm.initial();
    const double u0 = steady_pulse_width(id, config, r0);
    // 4. Test CT
    log.line(fmt::format("[4/6] Test CT: {:.0f} s, reference steps, resistance {}", config.ct.duration_s, config.ct.resistance));
    trials.ct = run_closed_loop(rig, "ct", ctl, u0, r0, config.ct.reference_rpm, runtime::StepSchedule(config.ct.resistance),
                                config.ct.duration_s);
    const TrackingEvaluation& ct = summary.ct.emplace(evaluate_tracking(*trials.ct, config));
    summary.timing.emplace_back("ct", trial_timing(*trials.ct));
    trial_stage("ct", *trials.ct);
    if (!rig.simulated()) log.line(timing_text(summary.timing.back().second));
    log.line(fmt::format("      {}; rise time {:.2f} s (t_rF = {} s), RMS error {:.2f} rpm, pulse width {:.0f}..{:.0f} us",
                         stop_text(*trials.ct), ct.rise_time_s, config.design.t_rF_s, ct.rms_error_rpm,
                         ct.pulse_width_range_us.first, ct.pulse_width_range_us.second));
    // 5. Test DR -- not after an operator stop
    const double rd = config.dr.reference_rpm;
    if (operator_stopped()) {
      log.line("      operator stop: no further test");
      not_run_from("dr", "operator stop");
      all_completed = false;
    } else {
      log.line(fmt::format("[5/6] Test DR: {:.0f} s at {} rpm, resistance steps", config.dr.duration_s, rd));
      trials.dr = run_closed_loop(rig, "dr", ctl, steady_pulse_width(id, config, rd), rd, runtime::StepSchedule(rd),
                                  config.dr.resistance, config.dr.duration_s);
      const RejectionEvaluation& dr = summary.dr.emplace(evaluate_rejection(*trials.dr, config));
      summary.timing.emplace_back("dr", trial_timing(*trials.dr));
      trial_stage("dr", *trials.dr);
      if (!rig.simulated()) log.line(timing_text(summary.timing.back().second));
      const RippleEvaluation& ripple = summary.ripple_with_sd.emplace(evaluate_ripple(*trials.dr, config));
      log.line(fmt::format("      {}; max deviation {:.2f} rpm; ripple at the cadence frequency: cadence {:.2f} rpm, pulse width {:.2f} us",
                           stop_text(*trials.dr), dr.max_deviation_rpm, ripple.cadence_rpm, ripple.pulse_width_us));
      all_completed = all_completed && trials.ct->loop.completed() && trials.dr->loop.completed();
    }
    // 6. the comparison without S_d
    if (operator_stopped()) {
      if (config.compare_without_sd) {
        stages.not_run("ct_without_sd", true, "operator stop");
        stages.not_run("dr_without_sd", true, "operator stop");
      }
    } else if (summary.without_sd && summary.without_sd->accepted) {
      log.line("[6/6] Tests CT and DR with the controller designed without S_d");
      const CadenceController& c2 = *summary.without_sd;
      trials.ct_without_sd = run_closed_loop(rig, "ct_without_sd", c2, steady_pulse_width(id, config, r0), r0,
                                             config.ct.reference_rpm, runtime::StepSchedule(config.ct.resistance),
                                             config.ct.duration_s);
      summary.ct_without_sd = evaluate_tracking(*trials.ct_without_sd, config);
      summary.timing.emplace_back("ct_without_sd", trial_timing(*trials.ct_without_sd));
      trial_stage("ct_without_sd", *trials.ct_without_sd);
      if (!rig.simulated()) log.line(timing_text(summary.timing.back().second));
      all_completed = all_completed && trials.ct_without_sd->loop.completed();
      if (!operator_stopped()) {
        trials.dr_without_sd = run_closed_loop(rig, "dr_without_sd", c2, steady_pulse_width(id, config, rd), rd,
                                               runtime::StepSchedule(rd), config.dr.resistance, config.dr.duration_s);
        summary.dr_without_sd = evaluate_rejection(*trials.dr_without_sd, config);
        summary.timing.emplace_back("dr_without_sd", trial_timing(*trials.dr_without_sd));
        trial_stage("dr_without_sd", *trials.dr_without_sd);
        if (!rig.simulated()) log.line(timing_text(summary.timing.back().second));
        const RippleEvaluation& ripple = summary.ripple_without_sd.emplace(evaluate_ripple(*trials.dr_without_sd, config));
        log.line(fmt::format("      CT {}, DR {}; ripple at the cadence frequency: cadence {:.2f} rpm, pulse width {:.2f} us",
                             stop_text(*trials.ct_without_sd), stop_text(*trials.dr_without_sd), ripple.cadence_rpm,
                             ripple.pulse_width_us));
        all_completed = all_completed && trials.dr_without_sd->loop.completed();
      } else {
        stages.not_run("dr_without_sd", true, "operator stop");
        all_completed = false;
      }
    } else if (summary.without_sd) {
      log.line("[6/6] comparison skipped: the design without S_d was refused (" + summary.without_sd->refusal + ")");
    } else {
      log.line("[6/6] comparison without S_d disabled (compare_without_sd = false)");
    }
  } else {
    log.line("      the design fails its margins: no closed-loop test is run (" + ctl.refusal + ")");
  }
  summary.all_trials_completed = all_completed;
  if (const simulation::SimulatedWorld* w = rig.world()) {
    double f = 0.0;
    for (std::size_t i = 0; i < w->cyclist().muscle_count(); ++i) f += w->cyclist().fitness(i);
    summary.simulation = IsotonicSummary::SimulationState{
        f / static_cast<double>(std::max<std::size_t>(1, w->cyclist().muscle_count())), w->time_s()};
  }
  return finish();
}

}  // namespace fesctl::sessions
