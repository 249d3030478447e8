#include "fesctl/sessions/isotonic_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/control/rst.hpp"
#include "fesctl/runtime/loop_interfaces.hpp"
#include "fesctl/runtime/rst_command.hpp"
#include "fesctl/sessions/isotonic_design.hpp"
#include "fesctl/sessions/isotonic_evaluation.hpp"
#include "fesctl/sessions/isotonic_identification.hpp"
#include "fesctl/sessions/isotonic_report.hpp"
#include "fesctl/sessions/isotonic_rig.hpp"

namespace fesctl::sessions {

namespace {

using nlohmann::json;

/// Progress lines to the terminal and to <out>/session.log.
class SessionLog {
 public:
  SessionLog(const std::string& path, std::ostream* terminal) : file_(path), terminal_(terminal) {
    if (!file_) throw std::invalid_argument(fmt::format("cannot write '{}'", path));
  }
  void line(const std::string& text) {
    file_ << text << '\n';
    file_.flush();
    if (terminal_ != nullptr) *terminal_ << text << std::endl;
  }

 private:
  std::ofstream file_;
  std::ostream* terminal_;
};

json polynomial_json(const poly::Polynomial& p) { return p.coeffs(); }

json controller_json(const CadenceController& c) {
  json j;
  j["with_sd"] = c.with_sd;
  j["accepted"] = c.accepted;
  j["refusal"] = c.refusal;
  j["omega_d_rad_s"] = c.omega_d_rad_s;
  j["R"] = polynomial_json(c.design.rst.R);
  j["S"] = polynomial_json(c.design.rst.S);
  j["T"] = polynomial_json(c.design.rst.T);
  j["A_aw"] = polynomial_json(c.design.rst.A_aw);
  j["Sd"] = polynomial_json(c.design.Sd);
  j["Rd"] = polynomial_json(c.design.Rd);
  if (c.design.Dc) j["Dc"] = polynomial_json(*c.design.Dc);
  if (c.design.C) j["C"] = polynomial_json(*c.design.C);
  j["A_cl"] = polynomial_json(c.design.A_cl);
  j["margins"] = {{"gain", c.margins.gain},
                  {"phase_deg", c.margins.phase_deg},
                  {"delay_s", c.margins.delay_s},
                  {"max_sensitivity", c.margins.max_sensitivity},
                  {"w_gain_crossover_rad_s", c.margins.w_gain_crossover_rad_s},
                  {"w_phase_crossover_rad_s", c.margins.w_phase_crossover_rad_s}};
  j["S_at_cadence"] = c.S_at_omega_d;
  j["W_at_cadence_us_per_rpm"] = c.W_at_omega_d;
  j["reference_rise_time_s"] = c.reference_rise_time_s;
  j["stable"] = c.design.analysis ? c.design.analysis->stable : false;
  return j;
}

json timing_json(const TestRecord& r) {
  const runtime::TimingStatistics& t = r.loop.timing;
  json j = {{"ticks", r.loop.ticks},
          {"tick_compute_mean_us", t.compute_s().mean * 1e6},
          {"tick_compute_max_us", t.compute_s().max * 1e6},
          {"overruns", t.overruns()},
          {"wall_time_s", r.wall_time_s},
          {"speed_vs_real_time", r.wall_time_s > 0 ? r.loop.duration_s / r.wall_time_s : 0.0}};
  if (r.spin_up_s > 0.0) {  // hardware: the motor brought the crank up to speed first
    j["spin_up_s"] = r.spin_up_s;
    j["spun_up"] = r.spun_up;
  }
  return j;
}

std::string stop_text(const TestRecord& r) {
  const std::string spin = r.spun_up ? "" : fmt::format(" (the motor had not brought the crank up to speed in {:.1f} s)", r.spin_up_s);
  if (r.loop.completed()) return "completed" + spin;
  return fmt::format("STOPPED at {:.2f} s: {}{}", r.loop.stop_time_s, runtime::to_string(r.loop.stop_reason), spin);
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

TestRecord run_closed_loop(IsotonicRig& rig, const std::string& name, const CadenceController& c, double u0,
                           double r0, double y0, const runtime::StepSchedule& reference,
                           const runtime::StepSchedule& resistance, double duration_s) {
  control::Rst rst(c.design.rst);
  rst.reset(u0, r0, y0);
  runtime::RstCommand command(rst);
  return rig.run_test(name, command, reference, resistance, duration_s);
}

}  // namespace

IsotonicSessionResult run_isotonic_session(IsotonicConfig config, const IsotonicSessionOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("--out: an output directory is required");
  if (options.seed) config.seed = *options.seed;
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
                       options.devices, config.seed, Ts));
  // Every check on configuration and devices happens in the rig's constructor, before any
  // stimulation.
  IsotonicRig rig(config, options.devices, logs, options.stop_flag);
  const auto operator_stopped = [&] { return options.stop_flag != nullptr && options.stop_flag->load(); };
  log.line(fmt::format("  stimulation: {} channels, {} Hz; nominal resistance {:.3g}", rig.pattern_settings().channels.size(),
                       config.stimulation.frequency_Hz, rig.nominal_resistance()));
  if (!rig.simulated()) {
    log.line(fmt::format("  link latency {:.1f} ms (sample age + next channel-list pass) added to the pattern latency",
                         rig.link_latency_s() * 1e3));
  }

  json summary;
  summary["session"] = "isotonic-cadence";
  summary["subject"] = config.subject;
  summary["devices"] = options.devices;
  summary["link_latency_s"] = rig.link_latency_s();
  summary["seed"] = config.seed;
  summary["Ts_s"] = Ts;
  json timing;
  json stop_reasons;
  ReportInputs report;
  report.config = &config;

  // 1. Test PRBS
  log.line(fmt::format("[1/6] Test PRBS: {:.0f} s open loop, {:.0f} +- {:.0f} us, {} samples per bit, resistance {}",
                       config.prbs.duration_s, config.prbs.mean_us, config.prbs.amplitude_us, config.prbs.bit_samples,
                       config.prbs.resistance));
  runtime::SequenceCommand prbs_command(prbs_pulse_widths_us(config), Ts);
  report.prbs = rig.run_test("prbs", prbs_command, runtime::StepSchedule(0.0), runtime::StepSchedule(config.prbs.resistance),
                             config.prbs.duration_s);
  summary["prbs"] = loop_summary(report.prbs);
  timing["prbs"] = timing_json(report.prbs);
  stop_reasons["prbs"] = summary["prbs"]["stop_reason"];
  result.prbs_stop_reason = std::string(runtime::to_string(report.prbs.loop.stop_reason));
  log.line(fmt::format("      {} ({:.2f} s wall), mean cadence {:.1f} rpm", stop_text(report.prbs), report.prbs.wall_time_s,
                       [&] {
                         double s = 0.0;
                         for (double v : report.prbs.cadence_rpm) s += v;
                         return report.prbs.cadence_rpm.empty() ? 0.0 : s / static_cast<double>(report.prbs.cadence_rpm.size());
                       }()));

  // 2. identification
  log.line("[2/6] identification: linear detrend, nk by correlation, deg F compared");
  if (operator_stopped() || !report.prbs.loop.completed()) {
    // Nothing to identify from: write what there is and stop.
    summary["stop_reasons"] = stop_reasons;
    summary["design_accepted"] = false;
    summary["all_tests_completed"] = false;
    summary["timing"] = timing;
    result.summary = summary;
    std::ofstream(result.summary_path) << summary.dump(2) << '\n';
    report.summary = &result.summary;
    write_isotonic_report(report, out, options.plots);
    log.line(fmt::format("      Test PRBS did not complete ({}): session ended", stop_text(report.prbs)));
    log.line(fmt::format("summary: {}", result.summary_path));
    log.line(fmt::format("report:  {}", result.report_path));
    return result;
  }
  result.prbs_completed = true;
  report.identification = identify_cadence_model(report.prbs, config);
  const IdentificationResult& id = *report.identification;
  json model;
  model["nk"] = id.nk;
  model["nk_method"] = id.nk_method;
  model["dc_gain"] = id.dc_gain_rpm_per_us;
  model["dc_gain_unit"] = "rpm/us";
  model["time_constant_s"] = id.time_constant_s;
  model["rise_time_s"] = id.rise_time_s;
  model["B"] = id.plant.B().coeffs();
  model["F"] = id.plant.A().coeffs();
  model["den_degree"] = id.candidates[id.chosen].den_degree;
  model["delay_correlation"] = id.delay_correlation;
  model["delay_bound"] = id.delay_bound;
  json cands = json::array();
  for (const CandidateModel& c : id.candidates) {
    cands.push_back({{"den_degree", c.den_degree}, {"B", c.B}, {"F", c.F}, {"fit_validation_percent", c.fit_validation_percent},
                     {"fit_estimation_percent", c.fit_estimation_percent}});
    log.line(fmt::format("      deg F = {}: fit {:.1f} % (validation), {:.1f} % (estimation){}", c.den_degree,
                         c.fit_validation_percent, c.fit_estimation_percent, &c == &id.candidates[id.chosen] ? "  <- chosen" : ""));
  }
  model["candidates"] = cands;
  log.line(fmt::format("      nk = {} by {}", id.nk, id.nk_method));
  summary["model"] = model;
  log.line(fmt::format("      model: q^-{} {} / ({}), DC gain {:.3f} rpm/us, time constant {:.2f} s, rise time {:.2f} s", id.nk,
                       id.plant.B().to_string(), id.plant.A().to_string(), id.dc_gain_rpm_per_us, id.time_constant_s,
                       id.rise_time_s));

  // 3. design
  log.line(fmt::format("[3/6] LQG design: rho = {}, t_obs = {} s, t_rF = {} s, R_d = Delta, S_d at {} rpm ({:.2f} rad/s)",
                       config.design.rho, config.design.t_obs_s, config.design.t_rF_s, config.design.sd_cadence_rpm,
                       config.design.sd_cadence_rpm * 2.0 * M_PI / 60.0));
  report.with_sd = design_cadence_controller(id.plant, config, true);
  if (config.compare_without_sd) report.without_sd = design_cadence_controller(id.plant, config, false);
  const CadenceController& ctl = *report.with_sd;
  json controller;
  controller["with_sd"] = controller_json(ctl);
  if (report.without_sd) controller["without_sd"] = controller_json(*report.without_sd);
  summary["controller"] = controller;
  summary["margins"] = controller["with_sd"]["margins"];
  for (const CadenceController* c : {&*report.with_sd, report.without_sd ? &*report.without_sd : nullptr}) {
    if (c == nullptr) continue;
    log.line(fmt::format("      {}: gain margin {:.2f}, phase margin {:.1f} deg, max|S| {:.2f}, |S(w_d)| {:.3f}, |W(w_d)| {:.2e} -> {}",
                         c->with_sd ? "with S_d   " : "without S_d", c->margins.gain, c->margins.phase_deg,
                         c->margins.max_sensitivity, c->S_at_omega_d, c->W_at_omega_d,
                         c->accepted ? "accepted" : "REFUSED: " + c->refusal));
  }
  result.design_accepted = ctl.accepted;
  result.design_refusal = ctl.refusal;

  bool all_completed = report.prbs.loop.completed();
  if (ctl.accepted) {
    const double r0 = config.ct.reference_rpm.initial();
    const double u0 = steady_pulse_width(id, config, r0);
    // 4. Test CT
    log.line(fmt::format("[4/6] Test CT: {:.0f} s, reference steps, resistance {}", config.ct.duration_s, config.ct.resistance));
    report.ct = run_closed_loop(rig, "ct", ctl, u0, r0, r0, config.ct.reference_rpm, runtime::StepSchedule(config.ct.resistance),
                                config.ct.duration_s);
    summary["ct"] = evaluate_tracking(*report.ct, config);
    timing["ct"] = timing_json(*report.ct);
    log.line(fmt::format("      {}; rise time {:.2f} s (t_rF = {} s), RMS error {:.2f} rpm, pulse width {:.0f}..{:.0f} us",
                         stop_text(*report.ct), summary["ct"]["rise_time_s"].is_number() ? summary["ct"]["rise_time_s"].get<double>() : NAN,
                         config.design.t_rF_s, summary["ct"]["rms_error_rpm"].get<double>(),
                         summary["ct"]["pulse_width_range_us"][0].get<double>(), summary["ct"]["pulse_width_range_us"][1].get<double>()));
    // 5. Test DR -- not after an operator stop
    const double rd = config.dr.reference_rpm;
    json ripple;
    ripple["omega_d_rad_s"] = ctl.omega_d_rad_s;
    if (operator_stopped()) {
      log.line("      operator stop: no further test");
      all_completed = false;
    } else {
      log.line(fmt::format("[5/6] Test DR: {:.0f} s at {} rpm, resistance steps", config.dr.duration_s, rd));
      report.dr = run_closed_loop(rig, "dr", ctl, steady_pulse_width(id, config, rd), rd, rd, runtime::StepSchedule(rd),
                                  config.dr.resistance, config.dr.duration_s);
      summary["dr"] = evaluate_rejection(*report.dr, config);
      timing["dr"] = timing_json(*report.dr);
      ripple["with_sd"] = evaluate_ripple(*report.dr, config);
      log.line(fmt::format("      {}; max deviation {:.2f} rpm; ripple at the cadence frequency: cadence {:.2f} rpm, pulse width {:.2f} us",
                           stop_text(*report.dr), summary["dr"]["max_deviation_rpm"].get<double>(),
                           ripple["with_sd"]["cadence_rpm"].get<double>(), ripple["with_sd"]["pulse_width_us"].get<double>()));
      all_completed = all_completed && report.ct->loop.completed() && report.dr->loop.completed();
    }
    // 6. the comparison without S_d
    if (operator_stopped()) {
      // nothing more
    } else if (report.without_sd && report.without_sd->accepted) {
      log.line("[6/6] Tests CT and DR with the controller designed without S_d");
      const CadenceController& c2 = *report.without_sd;
      report.ct_without = run_closed_loop(rig, "ct_without_sd", c2, steady_pulse_width(id, config, r0), r0, r0,
                                          config.ct.reference_rpm, runtime::StepSchedule(config.ct.resistance), config.ct.duration_s);
      summary["ct_without_sd"] = evaluate_tracking(*report.ct_without, config);
      timing["ct_without_sd"] = timing_json(*report.ct_without);
      all_completed = all_completed && report.ct_without->loop.completed();
      if (!operator_stopped()) {
        report.dr_without = run_closed_loop(rig, "dr_without_sd", c2, steady_pulse_width(id, config, rd), rd, rd,
                                            runtime::StepSchedule(rd), config.dr.resistance, config.dr.duration_s);
        summary["dr_without_sd"] = evaluate_rejection(*report.dr_without, config);
        timing["dr_without_sd"] = timing_json(*report.dr_without);
        ripple["without_sd"] = evaluate_ripple(*report.dr_without, config);
        log.line(fmt::format("      CT {}, DR {}; ripple at the cadence frequency: cadence {:.2f} rpm, pulse width {:.2f} us",
                             stop_text(*report.ct_without), stop_text(*report.dr_without),
                             ripple["without_sd"]["cadence_rpm"].get<double>(), ripple["without_sd"]["pulse_width_us"].get<double>()));
        all_completed = all_completed && report.dr_without->loop.completed();
      } else {
        all_completed = false;
      }
    } else if (report.without_sd) {
      log.line("[6/6] comparison skipped: the design without S_d was refused (" + report.without_sd->refusal + ")");
    } else {
      log.line("[6/6] comparison without S_d disabled (compare_without_sd = false)");
    }
    summary["ripple"] = ripple;
  } else {
    log.line("      the design fails its margins: no closed-loop test is run (" + ctl.refusal + ")");
  }
  for (const char* t : {"ct", "dr", "ct_without_sd", "dr_without_sd"}) {
    if (summary.contains(t)) stop_reasons[t] = summary[t]["stop_reason"];
  }
  summary["stop_reasons"] = stop_reasons;
  summary["design_accepted"] = result.design_accepted;
  summary["all_tests_completed"] = all_completed;
  if (const simulation::SimulatedWorld* w = rig.world()) {
    double f = 0.0;
    for (std::size_t i = 0; i < w->cyclist().muscle_count(); ++i) f += w->cyclist().fitness(i);
    summary["simulation"] = {{"mean_muscle_fitness_at_end", f / static_cast<double>(std::max<std::size_t>(1, w->cyclist().muscle_count()))},
                             {"simulated_time_s", w->time_s()}};
  }
  summary["timing"] = timing;
  result.all_tests_completed = all_completed;
  result.summary = summary;
  {
    std::ofstream f(result.summary_path);
    f << summary.dump(2) << '\n';
    if (!f) throw std::runtime_error(fmt::format("cannot write '{}'", result.summary_path));
  }
  log.line("      report: rendering plots and HTML");
  report.summary = &summary;
  write_isotonic_report(report, out, options.plots);
  log.line(fmt::format("summary: {}", result.summary_path));
  log.line(fmt::format("report:  {}", result.report_path));
  return result;
}

}  // namespace fesctl::sessions
