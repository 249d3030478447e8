#include "fesctl/sessions/crank_estimation/crank_estimation_session.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/sessions/common/csv_journal.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/sessions/common/session_stages.hpp"

namespace fesctl::sessions {

namespace {

constexpr const char* kJournalHeader =
    "t_s,pulse_width_us,cadence_T_measured_rpm,motor_moment_measured_Nm,angle_measured_deg,angle_deg,angle_"
    "true_deg,"
    "cadence_rpm,cadence_true_rpm,k_omega,k_omega_true,motor_moment_Nm,active_torque_Nm,active_torque_true_"
    "Nm";
constexpr int kPlotDecimation = 4;  // 200 Hz -> 50 Hz in the figures

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.4f}", v) : std::string(); }

SessionOutcome run(const SessionRequest& request) {
  if (request.devices != "sim")
    throw std::invalid_argument(fmt::format(
        "--devices {}: the crank estimation runs on the virtual motorised ergometer only (--devices sim)",
        request.devices));
  CrankEstimationConfig config = load_crank_estimation_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  std::filesystem::create_directories(request.out_dir);
  SessionLog log(request.out_dir + "/session.log", request.progress);
  CsvJournal journal(request.out_dir + "/logs", kJournalHeader);
  CrankEstimationTraces traces;
  std::string stage;
  long step = 0;
  const simulation::CrankEstimationObserver on_sample = [&](const simulation::CrankEstimationSample& s) {
    const std::string name = s.test == "P" ? std::string("P") : s.test + "_" + s.sensors;
    if (name != stage) {
      stage = name;
      step = 0;
      log.line("test " +
               (s.test == "P" ? std::string("P (passive, then stimulated)") : s.test + ", " + s.sensors));
    }
    journal.row(
        name,
        fmt::format("{:.3f},{:.1f},{},{},{},{},{},{},{},{:.5f},{:.5f},{},{},{}", s.t_s, s.pulse_width_us,
                    number(s.cadence_T_measured_rpm), number(s.motor_moment_measured_Nm),
                    number(s.angle_measured_deg), number(s.angle_deg), number(s.angle_true_deg),
                    number(s.cadence_rpm), number(s.cadence_true_rpm), s.k_omega, s.k_omega_true,
                    number(s.motor_moment_Nm), number(s.active_torque_Nm), number(s.active_torque_true_Nm)));
    // Every angle measurement is kept for the figures (the circles of Figs. 5.15/5.17).
    const bool keep = step++ % kPlotDecimation == 0 || std::isfinite(s.angle_measured_deg);
    if (!keep) return;
    if (s.test == "P")
      traces.test_p.push_back(s);
    else if (s.sensors == "sector_disk")
      (s.test == "A" ? traces.test_a : traces.test_b).push_back(s);
  };
  const simulation::CrankEstimationResult result =
      simulation::run_crank_estimation(config.options(), on_sample);

  for (const simulation::CrankEstimationTest& t : result.tests)
    log.line(fmt::format(
        "Test {} {:11s}: converged {} at {:.2f} s, angle error max {:.2f} deg rms {:.2f} deg, cadence "
        "error rms {:.2f} rpm, k_omega {:.4f} (true {:.4f})",
        t.name, t.sensors, t.converged ? "yes" : "NO", t.convergence_time_s,
        t.angle_error_deg_max_after_convergence, t.angle_error_deg_rms_after_convergence,
        t.cadence_error_rpm_rms, t.k_omega_final, t.k_omega_true));
  const simulation::ActiveTorqueEstimate& a = result.active_torque;
  log.line(fmt::format(
      "active torque (5.29), {} bins: rms error {:.2f} N m (true rms {:.2f} N m, correlation {:.2f}); "
      "per revolution {:.2f} N m rms over {} cycles",
      a.lut_bins, a.rms_error_Nm, a.rms_true_Nm, a.correlation, a.cycle_mean_error_Nm_rms, a.cycles));

  // A test whose EKF did not converge is refused: its numbers stay in the summary, but
  // the run does not report success on them: exit 2 as for a refused model (an estimate
  // that did not converge), the stages and all_tests_completed say which test.
  SessionStages stages;
  std::string refusal;
  for (const simulation::CrankEstimationTest& t : result.tests) {
    const std::string name = t.name + "_" + t.sensors;
    if (t.converged) {
      stages.completed(name, true);
      continue;
    }
    const std::string why = fmt::format(
        "the EKF did not converge: the angle error was still >= {} deg at {:.2f} s (convergence must "
        "come 10 s before the end of the {} s test)",
        config.angle_threshold_deg, t.convergence_time_s, config.test_duration_s);
    stages.record(name, true, StageStatus::refused, why);
    if (refusal.empty()) refusal = "Test " + t.name + " (" + t.sensors + "): " + why;
  }
  stages.completed("P", true);

  const std::vector<std::string> figures =
      write_crank_estimation_report(result, traces, request.out_dir, request.plots);
  nlohmann::json document;
  SessionHeader{"crank-estimation", request.command}.add_to(document);
  document.update(simulation::to_json(result));
  document["config"] = crank_estimation_config_to_json(config);
  document["journals"] = journal.files();
  document["figures"] = figures;
  document["stages"] = stages.to_json();
  document["all_tests_completed"] = stages.all_tests_completed();
  SessionOutcome out;
  if (!refusal.empty()) {
    out.exit = SessionExit::model_refused;
    out.message = "error: " + refusal;
    log.line(out.message);
  }
  out.document = document;
  out.summary_path = request.out_dir + "/summary.json";
  out.report_path = request.out_dir + "/report.html";
  write_summary(out.document, out.summary_path);
  log.line("wrote " + out.summary_path + ", " + out.report_path);
  return out;
}

}  // namespace

SessionDefinition crank_estimation_session() {
  SessionDefinition d;
  d.name = "crank-estimation";
  d.description =
      "Crank-state EKF on the virtual motorised ergometer (thesis 5.4.3-5.4.4): Tests A and B with the "
      "sector disk "
      "and the absolute sensor, Test P and the active torque; writes summary.json, logs and report.html";
  d.run = run;
  return d;
}

}  // namespace fesctl::sessions
