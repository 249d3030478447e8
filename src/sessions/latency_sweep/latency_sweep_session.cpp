#include "fesctl/sessions/latency_sweep/latency_sweep_session.hpp"

#include <chrono>
#include <filesystem>
#include <thread>

#include <fmt/format.h>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/runtime/loop_interfaces.hpp"
#include "fesctl/sessions/common/cycling_rig.hpp"
#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/sessions/isotonic/isotonic_session.hpp"

namespace fesctl::sessions {

using nlohmann::json;

json LatencySweepResult::to_json() const {
  json j;
  header.add_to(j);
  j["subject"] = subject;
  j["devices"] = devices;
  j["seed"] = seed;
  j["pulse_width_us"] = pulse_width_us;
  json pts = json::array();
  for (const LatencyPoint& p : points) pts.push_back(p.to_json());
  j["points"] = pts;
  j["chosen_latency_ms"] = chosen ? json(points[*chosen].latency_ms) : json(nullptr);
  if (chosen) j["chosen"] = points[*chosen].to_json();
  j["subject_latency_ms"] = subject_latency_ms ? json(*subject_latency_ms) : json(nullptr);
  j["completed"] = completed;
  j["journals"] = journals;
  j["figures"] = figures;
  j["config"] = config;
  return j;
}

namespace {

std::string write_plot(const LatencySweepResult& r, const std::string& out_dir) {
  report::Figure f;
  f.name = "latency_sweep";
  f.height_px = 560;
  report::Panel mean;
  mean.title = "Latency sweep (thesis 4.4.3): steady mean cadence at constant stimulation";
  mean.ylabel = "mean cadence [rpm]";
  report::Panel ripple;
  ripple.title = "cadence ripple";
  ripple.xlabel = "latency T_L [ms]";
  ripple.ylabel = "[rpm]";
  report::Series m{"mean cadence", {}, {}, "linespoints", "#1f5fa8"};
  report::Series sd{"ripple (std)", {}, {}, "linespoints", "#c0392b"};
  report::Series h1{"1st harmonic", {}, {}, "lines", "#2e8b57", 1.2, true};
  report::Series h2{"2nd harmonic", {}, {}, "lines", "#8e44ad", 1.2, true};
  for (const LatencyPoint& p : r.points) {
    if (!p.completed) continue;
    m.x.push_back(p.latency_ms);
    m.y.push_back(p.mean_cadence_rpm);
    for (report::Series* s : {&sd, &h1, &h2}) s->x.push_back(p.latency_ms);
    sd.y.push_back(p.ripple_rpm);
    h1.y.push_back(p.first_harmonic_rpm);
    h2.y.push_back(p.second_harmonic_rpm);
  }
  mean.series.push_back(m);
  ripple.series = {sd, h1, h2};
  if (r.chosen) {
    mean.x_markers.push_back(r.points[*r.chosen].latency_ms);
    ripple.x_markers.push_back(r.points[*r.chosen].latency_ms);
  }
  f.panels = {mean, ripple};
  std::filesystem::create_directories(out_dir + "/plots");
  std::string path = out_dir + "/plots/latency_sweep.svg";
  report::render_figure(f, path);
  return path;
}

SessionOutcome run(const SessionRequest& request) {
  LatencySweepConfig config = load_latency_sweep_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  const IsotonicConfig iso = config.isotonic();
  // all checks (limits against the device's range, channel list, crank) before a port opens
  SessionDevices devices = open_isotonic_devices(iso, request.devices);
  const bool simulated = devices.simulated();
  std::filesystem::create_directories(request.out_dir + "/logs");
  SessionLog log(request.out_dir + "/session.log", request.progress);

  LatencySweepResult result;
  result.header.command = request.command;
  result.subject = config.subject;
  result.devices = request.devices;
  result.seed = config.seed;
  result.pulse_width_us = config.pulse_width_us;
  result.config = latency_sweep_config_to_json(config);
  if (devices.subject && !devices.subject->pattern.channels.empty())
    result.subject_latency_ms = devices.subject->pattern.channels.front().latency_s * 1e3;
  const std::vector<double> latencies = config.latencies_ms();
  log.line(fmt::format("latency sweep on {} ({}): {} values {:.0f}-{:.0f} ms at {:.0f} us, {:.0f} Hz",
                       config.subject, request.devices, latencies.size(), latencies.front(), latencies.back(),
                       config.pulse_width_us, config.frequency_Hz));
  const auto operator_stopped = [&] { return request.stop_flag != nullptr && request.stop_flag->load(); };
  result.completed = true;
  for (std::size_t i = 0; i < latencies.size(); ++i) {
    if (operator_stopped()) {
      result.completed = false;
      break;
    }
    if (simulated && i > 0) devices = open_isotonic_devices(iso, request.devices);  // a rested rider
    if (!simulated && i > 0 && config.rest_s > 0.0) {
      log.line(fmt::format("  rest {:.0f} s", config.rest_s));
      std::this_thread::sleep_for(std::chrono::duration<double>(config.rest_s));
    }
    stim::PatternSettings pattern =
        session_pattern(iso, devices.subject ? &devices.subject->pattern : nullptr);
    for (stim::ChannelSettings& c : pattern.channels) c.latency_s = latencies[i] * 1e-3;
    CyclingRigSettings rs;
    rs.Ts_s = config.Ts_s();
    rs.stimulation_frequency_Hz = config.frequency_Hz;
    rs.safety = iso.safety;
    rs.initial_cadence_rpm = config.initial_cadence_rpm;
    rs.spin_up_timeout_s = iso.spin_up_timeout_s;
    rs.nominal_resistance = devices.subject ? devices.subject->cyclist.nominal_resistance_Nms : 1.0;
    CyclingRig rig(devices, pattern, rs, request.out_dir + "/logs", request.stop_flag);
    runtime::SequenceCommand constant({config.pulse_width_us}, config.Ts_s());
    const std::string name = fmt::format("latency_{:03.0f}ms", latencies[i]);
    const TrialRecord trial =
        rig.run_trial(name, constant, runtime::StepSchedule(config.initial_cadence_rpm),
                      runtime::StepSchedule(config.resistance), config.settle_s + config.measure_s);
    result.journals.push_back(trial.csv_path);
    LatencyPoint p;
    p.latency_ms = latencies[i];
    p.completed = trial.loop.completed();
    p.stop_reason = std::string(runtime::to_string(trial.loop.stop_reason));
    if (p.completed) {
      evaluate_steady_cadence(trial.t_s, trial.angle_rad, trial.cadence_rpm,
                              trial.t_s.front() + config.settle_s, p);
      log.line(fmt::format("  T_L {:3.0f} ms: mean {:.2f} rpm, ripple {:.2f} rpm (1st {:.2f}, 2nd {:.2f})",
                           p.latency_ms, p.mean_cadence_rpm, p.ripple_rpm, p.first_harmonic_rpm,
                           p.second_harmonic_rpm));
    } else {
      log.line(fmt::format("  T_L {:3.0f} ms: stopped ({})", p.latency_ms, p.stop_reason));
      if (operator_stopped()) result.completed = false;
    }
    result.points.push_back(p);
  }
  result.chosen = choose_latency(result.points, config.cadence_tolerance);
  if (result.chosen) {
    const LatencyPoint& c = result.points[*result.chosen];
    log.line(fmt::format("chosen T_L = {:.0f} ms: mean {:.2f} rpm, ripple {:.2f} rpm (thesis: 130 ms)",
                         c.latency_ms, c.mean_cadence_rpm, c.ripple_rpm));
  }
  if (request.plots && report::gnuplot_available() && result.chosen)
    result.figures.push_back(write_plot(result, request.out_dir));

  SessionOutcome out;
  out.document = result.to_json();
  out.summary_path = request.out_dir + "/summary.json";
  write_summary(out.document, out.summary_path);
  report::HtmlReport html("Latency sweep");
  html.paragraph(fmt::format("Subject {}, devices {}; constant pulse width {:.0f} us at {:.0f} Hz.",
                             config.subject, request.devices, config.pulse_width_us, config.frequency_Hz));
  std::vector<std::vector<std::string>> rows;
  for (const LatencyPoint& p : result.points) {
    rows.push_back({fmt::format("{:.0f}", p.latency_ms),
                    p.completed ? fmt::format("{:.2f}", p.mean_cadence_rpm) : "-",
                    p.completed ? fmt::format("{:.2f}", p.ripple_rpm) : "-", p.stop_reason});
  }
  html.table({"T_L [ms]", "mean cadence [rpm]", "ripple [rpm]", "end"}, rows);
  for (const std::string& f : result.figures) html.figure(f, "mean cadence and ripple over T_L");
  out.report_path = request.out_dir + "/report.html";
  html.write(out.report_path);
  log.line("wrote " + out.summary_path);
  if (!result.completed) {
    out.exit = SessionExit::operator_stop;
    out.message = "error: the sweep was stopped by the operator";
  } else if (!result.chosen) {
    out.exit = SessionExit::trial_stopped;
    out.message = "error: no trial of the sweep completed: no latency chosen";
  }
  return out;
}

}  // namespace

SessionDefinition latency_sweep_session() {
  SessionDefinition d;
  d.name = "latency-sweep";
  d.description =
      "Latency sweep (thesis 4.4.3): constant stimulation, T_L stepped; steady mean cadence and ripple per "
      "value, "
      "the T_L with high, smooth cadence; writes summary.json and report.html";
  d.run = run;
  return d;
}

}  // namespace fesctl::sessions
