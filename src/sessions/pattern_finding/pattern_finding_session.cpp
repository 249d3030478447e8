#include "fesctl/sessions/pattern_finding/pattern_finding_session.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/device_spec.hpp"
#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/sessions/common/csv_journal.hpp"
#include "fesctl/sessions/common/cycling_rig.hpp"
#include "fesctl/sessions/common/session_devices.hpp"
#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/simulation/virtual_dynamometer.hpp"
#include "fesctl/stim/crank_angle.hpp"
#include "fesctl/stim/pattern_file.hpp"

namespace fesctl::sessions {

using nlohmann::json;

namespace {

constexpr const char* kJournalHeader = "t_s,angle_deg,current_mA,phase,force_N,opposing_N,held_angle_deg";
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The geometric interval of Table 4.3 for a muscle (propose_pattern without margins).
const stim::ChannelSettings& geometric_channel(const stim::PatternSettings& geometric,
                                               const std::string& muscle) {
  const stim::MuscleGroup group = stim::muscle_group_named(muscle);
  const stim::Side side = stim::side_named(muscle);
  for (const stim::ChannelSettings& c : geometric.channels) {
    if (c.muscle == group && c.side == side) return c;
  }
  throw std::invalid_argument(fmt::format(
      "channel muscle = '{}': Table 4.3 gives intervals for quadriceps, hamstrings and gluteus only",
      muscle));
}

/// Ticks of a duration at the stimulation period (at least one).
int ticks(double duration_s, double Ts_s) {
  return std::max(1, static_cast<int>(std::lround(duration_s / Ts_s)));
}

/// Runs the procedure's ticks: sends the pulses of a tick, lets it pass on the dynamometer.
class IsometricBench {
 public:
  IsometricBench(const PatternFindingConfig& config, devices::Stimulator& stimulator,
                 devices::IsometricDynamometer& dynamometer, CsvJournal& journal,
                 const std::atomic<bool>* stop_flag)
      : config_(config),
        stimulator_(stimulator),
        dynamometer_(dynamometer),
        journal_(journal),
        stop_flag_(stop_flag) {}

  /// One isometric measurement: rest (baseline), stimulation, relaxation. Returns the
  /// force above the rest reading and the opposing share averaged over the end of the
  /// stimulation; false when a fault or an operator stop ended it.
  bool measure(const std::string& stage, int channel, double angle_deg, double current_mA, double& force_N,
               double& opposing_N) {
    dynamometer_.hold_at(stim::deg_to_rad(angle_deg));
    const double Ts = config_.Ts_s();
    const int n_rest = ticks(config_.rest_s, Ts), n_stim = ticks(config_.stimulation_s, Ts);
    const int n_avg = std::min(n_stim, ticks(config_.average_s, Ts)), n_relax = ticks(config_.relax_s, Ts);
    double rest_sum = 0.0, force_sum = 0.0, opposing_sum = 0.0;
    int rest_n = 0, avg_n = 0;
    const auto tick = [&](const char* phase,
                          double pulse_current_mA) -> std::optional<devices::DynamometerReading> {
      if (stop_flag_ != nullptr && stop_flag_->load()) {
        stop_reason_ = "operator_stop";
        return std::nullopt;
      }
      pulses_.fill(devices::ChannelPulse{});
      if (pulse_current_mA > 0.0)
        pulses_[static_cast<std::size_t>(channel)] = {pulse_current_mA, config_.pulse_width_us};
      stimulator_.update(pulses_);
      const devices::DynamometerReading r = dynamometer_.measure_for(Ts);
      const devices::StimulatorStatus status = stimulator_.status();
      if (status.fault != devices::StimulatorFault::none) {
        stop_reason_ =
            fmt::format("stimulator fault {} {}", devices::to_string(status.fault), status.detail());
        return std::nullopt;
      }
      if (!r.valid) {
        stop_reason_ = "dynamometer reading invalid";
        return std::nullopt;
      }
      t_s_ += Ts;
      journal_.row(
          stage,
          fmt::format("{:.3f},{:.2f},{:.2f},{},{:.4f},{},{:.4f}", t_s_, angle_deg, pulse_current_mA, phase,
                      r.tangential_force_N,
                      std::isfinite(r.opposing_force_N) ? fmt::format("{:.4f}", r.opposing_force_N) : "nan",
                      stim::rad_to_deg(r.held_angle_rad)));
      return r;
    };
    for (int k = 0; k < n_rest; ++k) {
      const auto r = tick("rest", 0.0);
      if (!r) return false;
      rest_sum += r->tangential_force_N;
      ++rest_n;
    }
    for (int k = 0; k < n_stim; ++k) {
      const auto r = tick("stimulation", current_mA);
      if (!r) return false;
      if (k >= n_stim - n_avg) {
        force_sum += r->tangential_force_N;
        opposing_sum += r->opposing_force_N;
        ++avg_n;
      }
    }
    for (int k = 0; k < n_relax; ++k) {
      if (!tick("relax", 0.0)) return false;
    }
    dynamometer_.release();
    force_N = force_sum / avg_n - rest_sum / rest_n;
    opposing_N = opposing_sum / avg_n;  // NaN stays NaN (a plain gauge)
    return true;
  }

  const std::string& stop_reason() const { return stop_reason_; }

 private:
  const PatternFindingConfig& config_;
  devices::Stimulator& stimulator_;
  devices::IsometricDynamometer& dynamometer_;
  CsvJournal& journal_;
  const std::atomic<bool>* stop_flag_;
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses_{};
  std::string stop_reason_;
  double t_s_ = 0.0;
};

/// Per muscle group, both sides get the weaker side's peak force (thesis §4.4.3: "even out
/// differences in muscle strength for the muscle groups and body sides").
void even_out_currents(std::vector<MuscleMeasurement>& muscles, double max_current_mA) {
  std::map<stim::MuscleGroup, double> weakest;
  for (const MuscleMeasurement& m : muscles) {
    if (!m.kept.found) continue;
    const stim::MuscleGroup g = stim::muscle_group_named(m.muscle);
    const auto it = weakest.find(g);
    weakest[g] = it == weakest.end() ? m.kept.peak_force_N : std::min(it->second, m.kept.peak_force_N);
  }
  for (MuscleMeasurement& m : muscles) {
    if (!m.kept.found) continue;
    m.target_force_N = weakest.at(stim::muscle_group_named(m.muscle));
    m.proposed_current_mA = current_for_force(m.line, m.target_force_N, max_current_mA);
  }
}

}  // namespace

json MuscleMeasurement::to_json() const {
  json points_json = json::array();
  for (const IsometricPoint& p : points) points_json.push_back(p.to_json());
  json j = {
      {"muscle", muscle},
      {"channel", channel},
      {"test_current_mA", test_current_mA},
      {"geometric_interval_deg", {geometric_start_deg, geometric_stop_deg}},
      {"points", points_json},
      {"interval_found", kept.found},
      {"peak_force_N", kept.peak_force_N},
      {"peak_angle_deg", points.empty() ? 0.0 : points[kept.peak_index].angle_deg},
      {"check_current_mA", check_current_mA},
      {"check_force_N", check_force_N},
      {"force_current_line",
       {{"valid", line.valid}, {"slope_N_per_mA", line.slope_N_per_mA}, {"threshold_mA", line.threshold_mA}}},
      {"target_force_N", target_force_N},
      {"proposed_current_mA", proposed_current_mA ? json(*proposed_current_mA) : json(nullptr)}};
  if (kept.found) j["static_interval_deg"] = {kept.start_deg, kept.stop_deg};
  return j;
}

json PatternFindingResult::to_json() const {
  json j;
  header.add_to(j);
  j["subject"] = subject;
  j["devices"] = devices;
  j["seed"] = seed;
  j["completed"] = completed;
  j["stop_reason"] = completed ? json(nullptr) : json(stop_reason);
  j["all_muscles_found"] = all_muscles_found;
  json muscles_json = json::array();
  for (const MuscleMeasurement& m : muscles) muscles_json.push_back(m.to_json());
  j["muscles"] = muscles_json;
  j["pattern"] = stim::pattern_to_json(pattern);
  j["pattern_path"] = pattern_path;
  j["journals"] = journals;
  j["figures"] = figures;
  j["config"] = config;
  return j;
}

PatternFindingResult find_pattern(const PatternFindingConfig& config, const stim::RiderGeometry& geometry,
                                  devices::Stimulator& stimulator, devices::IsometricDynamometer& dynamometer,
                                  SessionLog& log, CsvJournal& journal, const std::atomic<bool>* stop_flag) {
  config.validate();
  PatternFindingResult result;
  stim::PatternProposal whole;  // the geometric intervals of Table 4.3, no margin
  whole.margin_rad = 0.0;
  const stim::PatternSettings geometric = stim::propose_pattern(geometry, whole);
  // The channel list of every muscle to measure, at the test currents
  stim::PatternSettings test;
  test.decision_period_s = config.Ts_s();
  for (const PatternFindingChannel& c : config.channels) {
    stim::ChannelSettings s = geometric_channel(geometric, c.muscle);
    s.name = c.muscle;
    s.channel = c.channel;
    s.current_mA = c.current_mA;
    s.limits.max_current_mA = config.max_current_mA;
    s.limits.max_pulse_width_us = config.max_pulse_width_us;
    test.channels.push_back(s);
  }
  test.validate();
  stimulator.start(channel_list_config(test, config.frequency_Hz));
  IsometricBench bench(config, stimulator, dynamometer, journal, stop_flag);
  bool ok = true;
  for (std::size_t i = 0; i < config.channels.size() && ok; ++i) {
    const PatternFindingChannel& c = config.channels[i];
    const stim::ChannelSettings& g = test.channels[i];
    MuscleMeasurement m;
    m.muscle = c.muscle;
    m.channel = c.channel;
    m.test_current_mA = c.current_mA;
    m.geometric_start_deg = stim::rad_to_deg(g.start_rad);
    m.geometric_stop_deg = stim::rad_to_deg(g.stop_rad);
    const double span = span_deg(m.geometric_start_deg, m.geometric_stop_deg);
    const int n = std::max(1, static_cast<int>(std::floor(span / config.angle_step_deg + 1e-9)));
    log.line(fmt::format("{}: {} angles in the geometric interval {:.1f}-{:.1f} deg at {:.0f} mA, {:.0f} us",
                         c.muscle, n, m.geometric_start_deg, m.geometric_stop_deg, c.current_mA,
                         config.pulse_width_us));
    for (int k = 0; k < n && ok; ++k) {
      IsometricPoint p;
      p.angle_deg = wrap_deg(m.geometric_start_deg + (k + 0.5) * config.angle_step_deg);
      ok = bench.measure(c.muscle, c.channel, p.angle_deg, c.current_mA, p.force_N, p.opposing_N);
      const double positive = p.force_N + p.opposing_N;
      p.coactivation = std::isfinite(p.opposing_N) && positive > 0.0 ? p.opposing_N / positive : kNaN;
      if (ok) m.points.push_back(p);
    }
    if (!ok) break;
    m.kept = keep_sub_interval(m.points, config.angle_step_deg, config.min_force_fraction,
                               config.max_coactivation);
    if (m.kept.found) {
      // the second current at the best angle: the force-current line of this muscle
      m.check_current_mA = c.current_mA * config.check_current_fraction;
      double opposing = 0.0;
      ok = bench.measure(c.muscle, c.channel, m.points[m.kept.peak_index].angle_deg, m.check_current_mA,
                         m.check_force_N, opposing);
      m.line = force_current_line(c.current_mA, m.kept.peak_force_N, m.check_current_mA, m.check_force_N);
      log.line(fmt::format("  kept {:.1f}-{:.1f} deg; peak {:.1f} N at {:.1f} deg, {:.1f} N at {:.1f} mA",
                           m.kept.start_deg, m.kept.stop_deg, m.kept.peak_force_N,
                           m.points[m.kept.peak_index].angle_deg, m.check_force_N, m.check_current_mA));
    } else {
      log.line(
          fmt::format("  no angle with worthwhile force and little co-activation: {} is left out", c.muscle));
    }
    result.muscles.push_back(std::move(m));
  }
  stimulator.stop();
  dynamometer.release();
  result.completed = ok;
  result.stop_reason = bench.stop_reason();
  if (!ok) return result;

  even_out_currents(result.muscles, config.max_current_mA);
  result.pattern.decision_period_s = config.Ts_s();
  result.all_muscles_found = true;
  for (std::size_t i = 0; i < result.muscles.size(); ++i) {
    const MuscleMeasurement& m = result.muscles[i];
    if (!m.kept.found || !m.proposed_current_mA) {
      result.all_muscles_found = false;
      continue;
    }
    stim::ChannelSettings s = test.channels[i];
    s.start_rad = stim::deg_to_rad(m.kept.start_deg);
    s.stop_rad = stim::deg_to_rad(m.kept.stop_deg);
    s.current_mA = *m.proposed_current_mA;
    s.latency_s = config.latency_ms * 1e-3;
    result.pattern.channels.push_back(s);
    log.line(fmt::format("{}: static interval {:.1f}-{:.1f} deg, current {:.1f} mA (target {:.1f} N)",
                         m.muscle, m.kept.start_deg, m.kept.stop_deg, s.current_mA, m.target_force_N));
  }
  if (!result.pattern.channels.empty()) result.pattern.validate();
  return result;
}

std::vector<std::string> write_pattern_finding_plots(const PatternFindingResult& result,
                                                     const std::string& out_dir) {
  static const std::array<const char*, 6> kColors{"#1f5fa8", "#c0392b", "#2e8b57",
                                                  "#8e44ad", "#d35400", "#7f7f7f"};
  report::Figure forces;
  forces.name = "isometric_forces";
  report::Panel fp;
  fp.title = "Isometric tangential pedal force, one muscle group at a time (thesis 4.4.3)";
  fp.xlabel = "crank angle [deg]";
  fp.ylabel = "force above rest [N]";
  fp.x_range = std::make_pair(0.0, 360.0);
  report::Figure pattern;
  pattern.name = "static_pattern";
  report::Panel pp;
  pp.title =
      "Static pattern (Fig. 4.8(a)): geometric interval (Table 4.3, thin) and kept sub-interval (thick)";
  pp.xlabel = "crank angle [deg]";
  pp.ylabel = "muscle (row)";
  pp.x_range = std::make_pair(0.0, 360.0);
  pp.y_range = std::make_pair(0.0, static_cast<double>(result.muscles.size()) + 1.0);
  for (std::size_t i = 0; i < result.muscles.size(); ++i) {
    const MuscleMeasurement& m = result.muscles[i];
    const char* color = kColors[i % kColors.size()];
    report::Series s;
    s.title = m.muscle;
    s.style = "linespoints";
    s.color = color;
    // points in angle order (an interval may wrap through 0)
    std::vector<IsometricPoint> sorted = m.points;
    std::sort(sorted.begin(), sorted.end(),
              [](const auto& a, const auto& b) { return a.angle_deg < b.angle_deg; });
    for (const IsometricPoint& p : sorted) {
      s.x.push_back(p.angle_deg);
      s.y.push_back(p.force_N);
    }
    fp.series.push_back(s);
    const double row = static_cast<double>(i) + 1.0;
    const auto bar = [&](double start, double stop, bool thick, bool titled) {
      const auto segment = [&](double a, double b, bool first) {
        report::Series seg;
        seg.title = titled && first ? m.muscle : "";
        seg.x = {a, b};
        seg.y = {row, row};
        seg.color = color;
        seg.line_width = thick ? 8.0 : 1.5;
        seg.dashed = !thick;
        pp.series.push_back(seg);
      };
      if (stop > start) {
        segment(start, stop, true);
      } else {  // wraps through 0
        segment(start, 360.0, true);
        segment(0.0, stop, false);
      }
    };
    bar(m.geometric_start_deg, m.geometric_stop_deg, false, false);
    if (m.kept.found) bar(m.kept.start_deg, m.kept.stop_deg, true, true);
  }
  forces.panels.push_back(fp);
  pattern.panels.push_back(pp);
  std::vector<std::string> written;
  std::filesystem::create_directories(out_dir + "/plots");
  for (const report::Figure* f : {&forces, &pattern}) {
    const std::string path = out_dir + "/plots/" + f->name + ".svg";
    report::render_figure(*f, path);
    written.push_back(path);
  }
  return written;
}

namespace {

SessionOutcome run(const SessionRequest& request) {
  PatternFindingConfig config = load_pattern_finding_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  // Every check that needs no hardware happens here, before any port is opened.
  const devices::DeviceSpec spec = devices::parse_device_spec(request.devices);
  spec.check_stimulation_limits(pattern_finding_limits(config));
  if (spec.kind != devices::DeviceKind::sim) {
    throw std::invalid_argument(fmt::format(
        "--devices {}: pattern finding needs a dynamometer, and no dynamometer driver is registered; "
        "run it on the virtual subject (--devices sim) or implement devices::IsometricDynamometer for the "
        "gauge",
        request.devices));
  }
  SessionDevices devices = simulated_cycling_devices(config.subject, config.seed);
  if (config.channels.empty()) {
    for (const stim::ChannelSettings& c : devices.subject->pattern.channels) {
      config.channels.push_back({c.name, c.channel, c.current_mA});
    }
  }
  config.validate();
  spec.check_stimulation_limits(pattern_finding_limits(config));
  simulation::VirtualDynamometer dynamometer(*devices.world);

  std::filesystem::create_directories(request.out_dir);
  SessionLog log(request.out_dir + "/session.log", request.progress);
  CsvJournal journal(request.out_dir + "/logs", kJournalHeader);
  log.line(fmt::format("pattern finding on {} ({}), crank held by the virtual dynamometer", config.subject,
                       request.devices));
  PatternFindingResult result = find_pattern(config, devices.subject->cyclist.geometry, *devices.stimulator,
                                             dynamometer, log, journal, request.stop_flag);
  result.header.command = request.command;
  result.subject = config.subject;
  result.devices = request.devices;
  result.seed = config.seed;
  result.config = pattern_finding_config_to_json(config);
  result.journals = journal.files();
  if (result.completed && !result.pattern.channels.empty()) {
    result.pattern_path = request.out_dir + "/pattern.toml";
    std::ofstream out(result.pattern_path);
    out << "# static pattern from isometric pattern finding (fesctl session pattern-finding)\n"
        << stim::format_pattern(result.pattern);
    out.close();
    if (!out) throw std::runtime_error("cannot write " + result.pattern_path);
  }
  if (request.plots && report::gnuplot_available())
    result.figures = write_pattern_finding_plots(result, request.out_dir);

  SessionOutcome outcome;
  outcome.document = result.to_json();
  outcome.summary_path = request.out_dir + "/summary.json";
  write_summary(outcome.document, outcome.summary_path);
  report::HtmlReport html("Isometric pattern finding");
  html.paragraph(fmt::format("Subject {}, devices {}; pulse width {:.0f} us at {:.0f} Hz.", config.subject,
                             request.devices, config.pulse_width_us, config.frequency_Hz));
  std::vector<std::vector<std::string>> rows;
  for (const MuscleMeasurement& m : result.muscles) {
    rows.push_back({m.muscle, fmt::format("{:.0f}-{:.0f}", m.geometric_start_deg, m.geometric_stop_deg),
                    m.kept.found ? fmt::format("{:.0f}-{:.0f}", m.kept.start_deg, m.kept.stop_deg) : "none",
                    fmt::format("{:.1f}", m.kept.peak_force_N), fmt::format("{:.0f}", m.test_current_mA),
                    m.proposed_current_mA ? fmt::format("{:.1f}", *m.proposed_current_mA) : "-"});
  }
  html.table(
      {"muscle", "geometric [deg]", "kept [deg]", "peak force [N]", "test current [mA]", "proposed [mA]"},
      rows);
  for (const std::string& f : result.figures) html.figure(f, std::filesystem::path(f).stem().string());
  if (!result.completed) html.warning("stopped: " + result.stop_reason);
  outcome.report_path = request.out_dir + "/report.html";
  html.write(outcome.report_path);
  log.line("wrote " + outcome.summary_path + (result.pattern_path.empty() ? "" : ", " + result.pattern_path));
  if (!result.completed) {
    outcome.exit = request.stop_flag != nullptr && request.stop_flag->load() ? SessionExit::operator_stop
                                                                             : SessionExit::trial_stopped;
    outcome.message = "error: pattern finding was stopped (" + result.stop_reason + ")";
  } else if (!result.all_muscles_found) {
    outcome.exit = SessionExit::model_refused;
    outcome.message = "error: not every muscle gave a usable interval and current (see summary.json)";
  }
  return outcome;
}

}  // namespace

SessionDefinition pattern_finding_session() {
  SessionDefinition d;
  d.name = "pattern-finding";
  d.description =
      "Isometric pattern finding (thesis 4.4.3): crank held at discrete angles, one muscle at a time, "
      "tangential force; writes the static pattern file, summary.json and report.html";
  d.run = run;
  return d;
}

}  // namespace fesctl::sessions
