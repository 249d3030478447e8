#include "fesctl/sessions/ergometer_training/ergometer_training_session.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/estimation/passive_torque_table.hpp"
#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/report/plot.hpp"
#include "fesctl/sessions/common/manual_intensity.hpp"
#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/sessions/common/session_report.hpp"
#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::sessions {

namespace {

// Table 5.6 stimulates the quadriceps and the hamstrings
const std::vector<stim::MuscleGroup> kTable56Muscles{stim::MuscleGroup::quadriceps,
                                                     stim::MuscleGroup::hamstrings};
constexpr double kEkfSettle_s = 5.0;  // the passive-table samples start after the EKF has converged

ErgometerRigSettings rig_settings(const std::string& subject, std::uint64_t seed,
                                  const TrainingLoopSettings& l) {
  ErgometerRigSettings s;
  s.subject = subject;
  s.seed = seed;
  s.tick_s = 1e-3 * l.tick_ms;
  s.stimulation_every_ticks = l.stimulation_every_ticks;
  s.onset_ramp_pulses = l.onset_ramp_pulses;
  s.max_pulse_width_us = l.max_pulse_width_us;
  s.max_cadence_rpm = l.max_cadence_rpm;
  return s;
}

// "sim", or "sim+arduino_dial:PORT": the manual intensity from a dial (manual_intensity.hpp)
std::shared_ptr<devices::IntensityDial> check_devices(const SessionRequest& request,
                                                      const std::string& name) {
  return open_session_dial(request.devices, name);
}

report::Series series(std::string title, const std::vector<double>& x, const std::vector<double>& y,
                      bool dashed = false) {
  report::Series s;
  s.title = std::move(title);
  s.x = x;
  s.y = y;
  s.dashed = dashed;
  return s;
}

report::Panel panel(std::string title, std::string ylabel, std::vector<report::Series> s) {
  report::Panel p;
  p.title = std::move(title);
  p.xlabel = "t [s]";
  p.ylabel = std::move(ylabel);
  p.series = std::move(s);
  return p;
}

std::string write_report(const std::string& title, const report::Figure& figure, const std::string& out_dir,
                         bool plots, const std::vector<std::pair<std::string, std::string>>& rows) {
  report::HtmlReport html(title);
  html.key_values(rows);
  return finish_report(html, {figure}, out_dir, plots);
}

SessionOutcome finish(const nlohmann::json& document, const SessionRequest& request, bool completed,
                      const std::string& stop_reason) {
  SessionOutcome out;
  out.document = document;
  out.summary_path = request.out_dir + "/summary.json";
  write_summary(out.document, out.summary_path);
  if (!completed) {
    out.exit = SessionExit::trial_stopped;
    out.message = "warning: the test was stopped (" + stop_reason + ")";
  }
  return out;
}

SessionOutcome run_isokinetic_session(const SessionRequest& request) {
  IsokineticConfig config = load_isokinetic_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  const auto dial = check_devices(request, "ergometer-isokinetic");
  std::filesystem::create_directories(request.out_dir + "/logs");
  SessionLog log(request.out_dir + "/session.log", request.progress);
  log.line(fmt::format("isokinetic at {} rpm: {} s passive, then {} us", config.cadence_rpm, config.passive_s,
                       config.pulse_width_us));
  IsokineticResult r = run_isokinetic(config, dial.get());
  r.header.command = request.command;
  log.line(
      fmt::format("cadence variation {:.2f} rpm (passive {:.2f}), mean {:.2f} rpm, active torque {:.2f} N m "
                  "(true {:.2f})",
                  r.cadence_variation_rpm, r.passive_cadence_variation_rpm, r.mean_cadence_rpm,
                  r.active_torque_Nm, r.active_torque_true_Nm));
  write_trace_csv(r.trace, request.out_dir + "/logs/isokinetic.csv");
  report::Figure f;  // Fig. 5.21
  f.name = "fig_5_21_isokinetic";
  f.height_px = 800;
  const ErgometerTrace& t = r.trace;
  f.panels.push_back(
      panel("cadence (EKF) and reference", "cadence [rpm]",
            {series("cadence", t.t_s, t.cadence_rpm), series("reference", t.t_s, t.reference_rpm, true)}));
  f.panels.push_back(panel("pulse width", "pulse width [us]", {series("pw", t.t_s, t.pulse_width_us)}));
  f.panels.push_back(panel("active drive torque: estimated (5.29) and the rider's", "torque [N m]",
                           {series("estimated", t.t_s, r.active_torque_estimate_Nm),
                            series("rider", t.t_s, t.active_torque_Nm, true)}));
  SessionOutcome out = finish(r.to_json(), request, r.completed, r.stop_reason);
  out.report_path = write_report("fesctl ergometer-isokinetic", f, request.out_dir, request.plots,
                                 {{"cadence variation [rpm]", fmt::format("{:.2f}", r.cadence_variation_rpm)},
                                  {"active torque [N m]", fmt::format("{:.2f}", r.active_torque_Nm)}});
  return out;
}

SessionOutcome run_isotonic_session(const SessionRequest& request) {
  IsotonicErgometerConfig config = load_isotonic_ergometer_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  const auto dial = check_devices(request, "ergometer-isotonic");
  std::filesystem::create_directories(request.out_dir + "/logs");
  SessionLog log(request.out_dir + "/session.log", request.progress);
  IsotonicErgometerResult r = run_isotonic_ergometer(config, dial.get());
  r.header.command = request.command;
  for (const ResistanceStepAnswer& s : r.steps) {
    log.line(fmt::format("m_R {:.2f} -> {:.2f} N m at {} s: mean cadence {:.2f} -> {:.2f} rpm",
                         s.resisting_moment_before_Nm, s.resisting_moment_after_Nm, s.t_s,
                         s.mean_cadence_before_rpm, s.mean_cadence_after_rpm));
  }
  write_trace_csv(r.trace, request.out_dir + "/logs/isotonic.csv");
  report::Figure f;  // Fig. 5.22
  f.name = "fig_5_22_isotonic";
  f.height_px = 800;
  const ErgometerTrace& t = r.trace;
  f.panels.push_back(
      panel("cadence (EKF) and base cadence", "cadence [rpm]",
            {series("cadence", t.t_s, t.cadence_rpm), series("base", t.t_s, t.reference_rpm, true)}));
  f.panels.push_back(panel("pulse width", "pulse width [us]", {series("pw", t.t_s, t.pulse_width_us)}));
  f.panels.push_back(panel("motor moment (EKF)", "moment [N m]", {series("m_M", t.t_s, t.motor_moment_Nm)}));
  SessionOutcome out = finish(r.to_json(), request, r.completed, r.stop_reason);
  out.report_path = write_report("fesctl ergometer-isotonic", f, request.out_dir, request.plots, {});
  return out;
}

}  // namespace

stim::PatternSettings table_5_6_pattern(const std::string& subject, double offset_deg) {
  struct Row {
    const char* name;
    double start_deg, stop_deg;
  };
  // Table 5.6, degrees in the thesis ergometer's crank angle; the stop is in the cycling
  // direction (240-5 wraps through 360)
  constexpr Row kTable56[] = {{"right_quadriceps", 60.0, 185.0},
                              {"left_quadriceps", 240.0, 5.0},
                              {"right_hamstrings", 210.0, 360.0},
                              {"left_hamstrings", 30.0, 180.0}};
  constexpr double kTable56Latency_s = 0.150;
  stim::PatternSettings p = ergometer_pattern(subject, kTable56Muscles);
  for (const Row& row : kTable56) {
    const auto c = std::find_if(p.channels.begin(), p.channels.end(),
                                [&](const stim::ChannelSettings& ch) { return ch.name == row.name; });
    if (c == p.channels.end())
      throw std::invalid_argument(
          fmt::format("subject = '{}': its pattern has no channel '{}' (Table 5.6)", subject, row.name));
    c->start_rad = stim::wrap_angle(stim::deg_to_rad(row.start_deg + offset_deg));
    c->stop_rad = stim::wrap_angle(stim::deg_to_rad(row.stop_deg + offset_deg));
    c->latency_s = kTable56Latency_s;
  }
  return p;
}

nlohmann::json IsokineticResult::to_json() const {
  nlohmann::json j;
  header.add_to(j);
  j["config"] = config;
  j["cadence_variation_rpm"] = cadence_variation_rpm;
  j["passive_cadence_variation_rpm"] = passive_cadence_variation_rpm;
  j["mean_cadence_rpm"] = mean_cadence_rpm;
  j["active_torque_Nm"] = active_torque_Nm;
  j["active_torque_true_Nm"] = active_torque_true_Nm;
  j["completed"] = completed;
  j["stop_reason"] = stop_reason;
  j["loop_timing"] = loop_timing;
  return j;
}

nlohmann::json IsotonicErgometerResult::to_json() const {
  nlohmann::json j;
  header.add_to(j);
  j["config"] = config;
  nlohmann::json steps_json = nlohmann::json::array();
  for (const ResistanceStepAnswer& s : steps) {
    steps_json.push_back({{"t_s", s.t_s},
                          {"resisting_moment_before_Nm", s.resisting_moment_before_Nm},
                          {"resisting_moment_after_Nm", s.resisting_moment_after_Nm},
                          {"mean_cadence_before_rpm", s.mean_cadence_before_rpm},
                          {"mean_cadence_after_rpm", s.mean_cadence_after_rpm}});
  }
  j["steps"] = steps_json;
  j["completed"] = completed;
  j["stop_reason"] = stop_reason;
  j["loop_timing"] = loop_timing;
  return j;
}

IsokineticResult run_isokinetic(const IsokineticConfig& c, const devices::IntensityDial* dial) {
  IsokineticResult r;
  r.config = isokinetic_config_to_json(c);
  ErgometerRig rig(rig_settings(c.subject, c.seed, c.loop),
                   c.pattern == TrainingPattern::table_5_6 ? table_5_6_pattern(c.subject)
                                                           : ergometer_pattern(c.subject, kTable56Muscles));
  rig.start(0.0, c.cadence_rpm);
  rig.isokinetic(c.cadence_rpm);
  const runtime::StepSchedule pw(0.0, {{c.passive_s, c.pulse_width_us}});
  ErgometerPhase phase;
  phase.duration_s = c.duration_s;
  phase.pulse_width_us = &pw;
  std::optional<DialIntensity> from_dial;  // the manual intensity from a dial, after the passive phase
  if (dial != nullptr) phase.intensity = &from_dial.emplace(*dial, c.loop.max_pulse_width_us, c.passive_s);
  phase.reference_rpm = c.cadence_rpm;
  const ErgometerPhaseResult run = rig.run(phase, r.trace);
  r.completed = run.completed;
  r.stop_reason = run.stop_reason;
  r.loop_timing = timing_to_json(rig.timing());
  const ErgometerTrace& t = r.trace;
  std::vector<double> phi, moment;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t.t_s[i] >= kEkfSettle_s && t.t_s[i] < c.passive_s) {
      phi.push_back(t.angle_deg[i]);
      moment.push_back(t.motor_moment_Nm[i]);
    }
  }
  const auto lut = estimation::PassiveTorqueTable::from_passive_trial(phi, moment, c.lut_bins);  // (5.28)
  r.active_torque_estimate_Nm.assign(t.size(), 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t.t_s[i] >= c.passive_s)
      r.active_torque_estimate_Nm[i] = lut.active_torque_Nm(t.motor_moment_Nm[i], t.angle_deg[i]);
  }
  const double from = c.passive_s + c.settle_s, to = c.duration_s + 1.0;
  r.cadence_variation_rpm = peak_to_peak(t.t_s, t.cadence_rpm, from, to);
  r.passive_cadence_variation_rpm = peak_to_peak(t.t_s, t.cadence_rpm, kEkfSettle_s, c.passive_s);
  r.mean_cadence_rpm = window_mean(t.t_s, t.cadence_rpm, from, to);
  r.active_torque_Nm = window_mean(t.t_s, r.active_torque_estimate_Nm, from, to);
  r.active_torque_true_Nm = window_mean(t.t_s, t.active_torque_Nm, from, to);
  return r;
}

IsotonicErgometerResult run_isotonic_ergometer(const IsotonicErgometerConfig& c,
                                               const devices::IntensityDial* dial) {
  IsotonicErgometerResult r;
  r.config = isotonic_ergometer_config_to_json(c);
  ErgometerRig rig(rig_settings(c.subject, c.seed, c.loop), ergometer_pattern(c.subject, kTable56Muscles));
  rig.start(0.0, c.initial_cadence_rpm);
  const runtime::StepSchedule pw(c.pulse_width_us);
  // one phase per resisting moment: m_lower = m_R - M^_s (5.32) set between them
  std::vector<double> edges{0.0};
  for (const runtime::Step& s : c.resisting_moment_Nm.steps()) edges.push_back(s.t_s);
  edges.push_back(c.duration_s);
  r.completed = true;
  r.stop_reason = "end_of_test";
  for (std::size_t k = 0; k + 1 < edges.size() && r.completed; ++k) {
    const double m_R = c.resisting_moment_Nm.value_at(edges[k]);
    rig.isotonic(c.base_cadence_rpm, m_R - c.static_compensation_Nm, c.static_compensation_Nm);
    ErgometerPhase phase;
    phase.duration_s = edges[k + 1] - edges[k];
    phase.pulse_width_us = &pw;
    std::optional<DialIntensity> from_dial;  // the manual intensity from a dial
    if (dial != nullptr) phase.intensity = &from_dial.emplace(*dial, c.loop.max_pulse_width_us);
    phase.reference_rpm = c.base_cadence_rpm;
    const ErgometerPhaseResult run = rig.run(phase, r.trace);
    r.completed = run.completed;
    r.stop_reason = run.stop_reason;
  }
  r.loop_timing = timing_to_json(rig.timing());
  for (std::size_t k = 1; k + 1 < edges.size(); ++k) {
    ResistanceStepAnswer a;
    a.t_s = edges[k];
    a.resisting_moment_before_Nm = c.resisting_moment_Nm.value_at(edges[k - 1]);
    a.resisting_moment_after_Nm = c.resisting_moment_Nm.value_at(edges[k]);
    a.mean_cadence_before_rpm =
        window_mean(r.trace.t_s, r.trace.cadence_rpm, edges[k - 1] + c.settle_s, edges[k]);
    a.mean_cadence_after_rpm =
        window_mean(r.trace.t_s, r.trace.cadence_rpm, edges[k] + c.settle_s, edges[k + 1]);
    r.steps.push_back(a);
  }
  return r;
}

SessionDefinition ergometer_isokinetic_session() {
  SessionDefinition d;
  d.name = "ergometer-isokinetic";
  d.description =
      "Isokinetic FES cycling with the ergometer's built-in controller (thesis 5.6.1): passive phase, then "
      "stimulation; cadence variation and the estimated active torque";
  d.run = run_isokinetic_session;
  return d;
}

SessionDefinition ergometer_isotonic_session() {
  SessionDefinition d;
  d.name = "ergometer-isotonic";
  d.description =
      "Isotonic FES cycling with the ergometer's built-in controller (thesis 5.6.2): base cadence, steps of "
      "the "
      "resisting moment (5.32) and the cadence's answer";
  d.run = run_isotonic_session;
  return d;
}

}  // namespace fesctl::sessions
