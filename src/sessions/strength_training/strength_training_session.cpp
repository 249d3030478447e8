#include "fesctl/sessions/strength_training/strength_training_session.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/runtime/clock.hpp"
#include "fesctl/sessions/common/csv_journal.hpp"
#include "fesctl/sessions/common/session_devices.hpp"
#include "fesctl/sessions/common/session_log.hpp"

namespace fesctl::sessions {

using nlohmann::json;

json StrengthMuscleRecord::to_json() const {
  return {{"muscle", muscle},
          {"channel", channel},
          {"current_mA", current_mA},
          {"pulses", pulses},
          {"stimulated_s", stimulated_s},
          {"max_pulse_width_us", max_pulse_width_us},
          {"fitness_at_end", fitness_at_end ? json(*fitness_at_end) : json(nullptr)}};
}

json StrengthTrainingResult::to_json() const {
  json j;
  header.add_to(j);
  j["subject"] = subject;
  j["devices"] = devices;
  j["seed"] = seed;
  j["week"] = week;
  j["regime"] = {{"weeks", fmt::format("{}-{}", regime.first_week, regime.last_week)},
                 {"daily", fmt::format("{}x{:.0f} min", regime.bouts_per_day, regime.bout_min)},
                 {"alternative", regime.alternative},
                 {"comment", regime.comment}};
  j["bout_s"] = bout_s;
  j["elapsed_s"] = elapsed_s;
  j["ticks"] = ticks;
  j["cycles_completed"] = cycles_completed;
  json m = json::array();
  for (const StrengthMuscleRecord& r : muscles) m.push_back(r.to_json());
  j["muscles"] = m;
  j["completed"] = completed;
  j["stop_reason"] = stop_reason;
  j["journals"] = journals;
  j["figures"] = figures;
  j["config"] = config;
  return j;
}

namespace {

constexpr const char* kJournalHeader =
    "t_s,group,envelope,quadriceps_pulse_width_us,hamstrings_pulse_width_us,quadriceps_activation,"
    "hamstrings_activation,quadriceps_fitness,hamstrings_fitness";

/// The devices: the virtual subject's simulated stimulator, or the stimulator of the spec
/// (no crank needed). The limits were checked before.
SessionDevices open_trainer_devices(const StrengthTrainingConfig& config, const devices::DeviceSpec& spec,
                                    const std::string& spec_text) {
  if (spec.kind == devices::DeviceKind::sim) return simulated_cycling_devices(config.subject, config.seed);
  if (!spec.has_stimulator())
    throw std::invalid_argument(
        fmt::format("--devices {}: the strength trainer needs a stimulator", spec_text));
  devices::HardwareDevices hw = devices::open_devices(spec);
  SessionDevices d;
  d.spec = spec_text;
  d.stimulator = hw.stimulator;
  d.ergometer = hw.ergometer;
  d.clock = std::make_unique<runtime::SteadyClock>();
  return d;
}

std::string write_plot(const std::vector<double>& t, const std::vector<double>& quads,
                       const std::vector<double>& hams, const std::string& out_dir) {
  report::Figure f;
  f.name = "strength_programme";
  report::Panel p;
  p.title = "Strengthening programme (thesis 4.5): ramp 2 s, hold 6 s, ramp 2 s, pause 2 s per group, 20 Hz";
  p.xlabel = "time [s]";
  p.ylabel = "pulse width [us]";
  p.series.push_back({"quadriceps", t, quads, "steps", "#1f5fa8"});
  p.series.push_back({"hamstrings", t, hams, "steps", "#c0392b"});
  f.panels.push_back(p);
  std::filesystem::create_directories(out_dir + "/plots");
  std::string path = out_dir + "/plots/strength_programme.svg";
  report::render_figure(f, path);
  return path;
}

SessionOutcome run(const SessionRequest& request) {
  StrengthTrainingConfig config = load_strength_training_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  const devices::DeviceSpec spec = devices::parse_device_spec(request.devices);
  spec.check_stimulation_limits(strength_training_limits(config));  // before any port opens
  if (spec.kind != devices::DeviceKind::sim && config.channels.empty())
    throw std::invalid_argument(
        fmt::format("--devices {}: channel entries are required with hardware", request.devices));
  SessionDevices devices = open_trainer_devices(config, spec, request.devices);
  if (config.channels.empty()) {
    for (const stim::ChannelSettings& c : devices.subject->pattern.channels) {
      if (c.muscle == stim::MuscleGroup::quadriceps || c.muscle == stim::MuscleGroup::hamstrings)
        config.channels.push_back({c.name, c.channel, std::min(c.current_mA, config.max_current_mA)});
    }
  }
  config.validate();
  const StrengthProgramme programme(config.timing, config.programme_channels());

  std::filesystem::create_directories(request.out_dir);
  SessionLog log(request.out_dir + "/session.log", request.progress);
  CsvJournal journal(request.out_dir + "/logs", kJournalHeader);
  StrengthTrainingResult result;
  result.header.command = request.command;
  result.subject = config.subject;
  result.devices = request.devices;
  result.seed = config.seed;
  result.week = config.week;
  result.regime = regime_for_week(config.week);
  result.bout_s = config.bout_s();
  result.config = strength_training_config_to_json(config);
  for (const StrengthChannel& c : programme.channels()) {
    StrengthMuscleRecord r;
    r.muscle = c.muscle;
    r.channel = c.channel;
    r.current_mA = c.current_mA;
    result.muscles.push_back(r);
  }
  log.line(fmt::format("strength training, week {} ({}x{:.0f} min: {}), bout {:.1f} min on {}", config.week,
                       result.regime.bouts_per_day, result.regime.bout_min, result.regime.comment,
                       result.bout_s / 60.0, request.devices));

  devices::ChannelListConfig list;
  list.main_period_ms = 1000.0 / config.frequency_Hz;
  for (const StrengthChannel& c : programme.channels())
    list.active[static_cast<std::size_t>(c.channel)] = true;
  devices.stimulator->start(list);
  runtime::Clock& clock = *devices.clock;
  const double Ts = config.Ts_s(), t0 = clock.now_s();
  const long n_ticks = std::lround(result.bout_s / Ts);
  std::array<stim::ChannelPulse, stim::kMaxStimChannels> pulses{};
  std::vector<double> plot_t, plot_q, plot_h;
  result.stop_reason = "end_of_bout";
  const auto group_mean = [&](stim::MuscleGroup g, bool fitness) {
    if (!devices.world) return std::nan("");
    const plants::VirtualCyclist& c = devices.world->cyclist();
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < c.muscle_count(); ++i) {
      if (c.parameters().muscles[i].group != g) continue;
      sum += fitness ? c.fitness(i) : c.activation(i);
      ++n;
    }
    return n > 0 ? sum / n : std::nan("");
  };
  long k = 0;
  for (; k < n_ticks; ++k) {
    if (request.stop_flag != nullptr && request.stop_flag->load()) {
      result.stop_reason = "operator_stop";
      break;
    }
    const double t = static_cast<double>(k) * Ts;
    programme.pulses_at(t, pulses);
    devices.stimulator->update(pulses);
    const StrengthState s = programme.state_at(t);
    double quads_us = 0.0, hams_us = 0.0;
    for (std::size_t i = 0; i < programme.channels().size(); ++i) {
      const StrengthChannel& c = programme.channels()[i];
      const double w = pulses[static_cast<std::size_t>(c.channel)].pulse_width_us;
      (c.group == stim::MuscleGroup::quadriceps ? quads_us : hams_us) = std::max(w, 0.0);
      StrengthMuscleRecord& r = result.muscles[i];
      if (w > 0.0) {
        ++r.pulses;
        r.stimulated_s += Ts;
        r.max_pulse_width_us = std::max(r.max_pulse_width_us, w);
      }
    }
    clock.sleep_until(t0 + static_cast<double>(k + 1) * Ts);
    const devices::StimulatorStatus status = devices.stimulator->status();
    journal.row("bout", fmt::format("{:.3f},{},{:.4f},{:.1f},{:.1f},{:.4f},{:.4f},{:.4f},{:.4f}", t,
                                    stim::to_string(s.group), s.envelope, quads_us, hams_us,
                                    group_mean(stim::MuscleGroup::quadriceps, false),
                                    group_mean(stim::MuscleGroup::hamstrings, false),
                                    group_mean(stim::MuscleGroup::quadriceps, true),
                                    group_mean(stim::MuscleGroup::hamstrings, true)));
    if (t < 2.0 * programme.timing().cycle_s()) {
      plot_t.push_back(t);
      plot_q.push_back(quads_us);
      plot_h.push_back(hams_us);
    }
    if (status.fault != devices::StimulatorFault::none) {
      result.stop_reason =
          fmt::format("stimulator fault: {} {}", devices::to_string(status.fault), status.detail());
      ++k;
      break;
    }
  }
  devices.stimulator->stop();
  result.ticks = k;
  result.elapsed_s = static_cast<double>(k) * Ts;
  result.cycles_completed =
      static_cast<long>(std::floor(result.elapsed_s / programme.timing().cycle_s() + 1e-9));
  result.completed = result.stop_reason == "end_of_bout";
  if (devices.world) {
    const plants::VirtualCyclist& c = devices.world->cyclist();
    for (StrengthMuscleRecord& r : result.muscles) {
      for (std::size_t i = 0; i < c.muscle_count(); ++i) {
        if (c.parameters().muscles[i].channel == r.channel) r.fitness_at_end = c.fitness(i);
      }
    }
  }
  result.journals = journal.files();
  log.line(fmt::format("{} after {:.1f} s: {} cycles", result.stop_reason, result.elapsed_s,
                       result.cycles_completed));
  if (request.plots && report::gnuplot_available() && !plot_t.empty())
    result.figures.push_back(write_plot(plot_t, plot_q, plot_h, request.out_dir));

  SessionOutcome out;
  out.document = result.to_json();
  out.summary_path = request.out_dir + "/summary.json";
  write_summary(out.document, out.summary_path);
  report::HtmlReport html("Muscle-strengthening programme");
  html.paragraph(fmt::format("Week {} of the programme on {} ({}); bout {:.1f} of {:.1f} min, {} cycles.",
                             config.week, config.subject, request.devices, result.elapsed_s / 60.0,
                             result.bout_s / 60.0, result.cycles_completed));
  std::vector<std::vector<std::string>> schedule;
  for (const WeeklyRegime& r : strength_schedule()) {
    schedule.push_back({r.first_week == r.last_week ? fmt::format("{}", r.first_week)
                                                    : fmt::format("{}-{}", r.first_week, r.last_week),
                        fmt::format("{}x{:.0f} min{}", r.bouts_per_day, r.bout_min,
                                    r.alternative.empty() ? "" : " or " + r.alternative),
                        r.comment});
  }
  html.table({"week (Table 4.4)", "daily duration", "comments"}, schedule);
  std::vector<std::vector<std::string>> rows;
  for (const StrengthMuscleRecord& r : result.muscles) {
    rows.push_back({r.muscle, fmt::format("{:.0f}", r.current_mA), fmt::format("{}", r.pulses),
                    fmt::format("{:.1f}", r.stimulated_s),
                    r.fitness_at_end ? fmt::format("{:.3f}", *r.fitness_at_end) : "-"});
  }
  html.table({"muscle", "current [mA]", "pulses", "stimulated [s]", "fitness at end"}, rows);
  for (const std::string& f : result.figures) html.figure(f, "the first two cycles of the programme");
  if (!result.completed) html.warning("stopped: " + result.stop_reason);
  out.report_path = request.out_dir + "/report.html";
  html.write(out.report_path);
  log.line("wrote " + out.summary_path);
  if (!result.completed) {
    out.exit =
        result.stop_reason == "operator_stop" ? SessionExit::operator_stop : SessionExit::trial_stopped;
    out.message = "error: the bout was stopped (" + result.stop_reason + ")";
  }
  return out;
}

}  // namespace

SessionDefinition strength_training_session() {
  SessionDefinition d;
  d.name = "strength-training";
  d.description =
      "Muscle-strengthening programme (thesis 4.5, Table 4.4): alternating quadriceps/hamstrings at 20 Hz, "
      "one bout of the week; writes the journal, summary.json and report.html";
  d.run = run;
  return d;
}

}  // namespace fesctl::sessions
