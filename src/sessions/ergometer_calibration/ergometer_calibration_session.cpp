#include "fesctl/sessions/ergometer_calibration/ergometer_calibration_session.hpp"

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/sessions/common/csv_journal.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/common/session_log.hpp"

namespace fesctl::sessions {

namespace {

constexpr const char* kJournalHeader =
    "t_s,setting,cadence_raw,moment_raw,angle_count,ekf_angle_deg,ekf_cadence_rpm,ekf_k_omega,"
    "true_angle_deg,true_cadence_rpm,true_motor_moment_Nm,load_moment_Nm,pedalling_torque_Nm";

SessionOutcome run(const SessionRequest& request) {
  if (request.devices != "sim")
    throw std::invalid_argument(
        fmt::format("--devices {}: the ergometer calibration runs on the virtual motorised ergometer only "
                    "(--devices sim)",
                    request.devices));
  const ErgometerCalibrationConfig config = load_ergometer_calibration_config(request.config_path);
  std::filesystem::create_directories(request.out_dir);
  SessionLog log(request.out_dir + "/session.log", request.progress);
  CsvJournal journal(request.out_dir + "/logs", kJournalHeader);
  std::string stage;
  const simulation::CalibrationObserver on_sample = [&](const simulation::ErgometerCalibrationSample& s) {
    if (s.stage != stage) {
      stage = s.stage;
      log.line("run " + stage);
    }
    journal.row(s.stage,
                fmt::format("{:.3f},{},{},{},{},{:.4f},{:.4f},{:.5f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}",
                            s.t_s, s.setting, s.cadence_raw, s.moment_raw, s.angle_count, s.ekf_angle_deg,
                            s.ekf_cadence_rpm, s.ekf_k_omega, s.true_angle_deg, s.true_cadence_rpm,
                            s.true_motor_moment_Nm, s.load_moment_Nm, s.pedalling_torque_Nm));
  };
  const simulation::ErgometerCalibrationResult result =
      simulation::run_ergometer_calibration(config.options(), on_sample);

  const simulation::MotorMomentCalibration& m = result.motor_moment;
  const plants::ErgometerTruth& t = result.truth;
  log.line(fmt::format(
      "motor moment (5.7): k_ma {:.4f} +- {:.4f} (true {}), k_mb {:.4f} +- {:.4f} (true {}), "
      "M_s {:.3f} +- {:.3f} (true {}), k_f {:.4f} +- {:.4f} (true {}), J_c {:.3f}, residual {:.3f} N m",
      m.k_ma, m.k_ma_std, t.k_ma_Nm, m.k_mb, m.k_mb_std, t.k_mb_Nm, m.M_s, m.M_s_std, t.static_friction_Nm,
      m.k_f, m.k_f_std, t.damping_Nms, m.inertia_kgm2, m.residual_std_Nm));
  const simulation::MotorMomentCalibration& c = result.motor_moment_constant_speed;
  log.line(fmt::format(
      "motor moment (5.8), constant speed assumed: k_ma {:.4f} +- {:.4f}, M_s {:.3f}, residual {:.3f} N m",
      c.k_ma, c.k_ma_std, c.M_s, c.residual_std_Nm));
  const simulation::MomentLimitCalibration& l = result.moment_limits;
  log.line(fmt::format(
      "moment limits: k_lower_a {:.4f} +- {:.4f}, k_lower_b {:.3f} +- {:.3f}, k_upper_a {:.4f} +- {:.4f}",
      l.k_lower_a, l.k_lower_a_std, l.k_lower_b, l.k_lower_b_std, l.k_upper_a, l.k_upper_a_std));
  log.line(fmt::format(
      "static compensation (5.11): scm {} ({:.2f} N m); cadence reference (5.17): cad_r {} -> {:.2f} rpm",
      result.static_compensation.scm, result.static_compensation.moment_Nm, result.cadence_reference.cad_r,
      result.cadence_reference.achieved_cadence_rpm));

  const std::vector<std::string> figures =
      write_ergometer_calibration_report(result, config, request.out_dir, request.plots);
  SessionOutcome out;
  nlohmann::json document;
  SessionHeader{"ergometer-calibration", request.command}.add_to(document);
  document.update(simulation::to_json(result));
  document["config"] = ergometer_calibration_config_to_json(config);
  document["journals"] = journal.files();
  document["figures"] = figures;
  out.document = document;
  out.summary_path = request.out_dir + "/summary.json";
  out.report_path = request.out_dir + "/report.html";
  write_summary(out.document, out.summary_path);
  log.line("wrote " + out.summary_path + ", " + out.report_path);
  return out;
}

}  // namespace

SessionDefinition ergometer_calibration_session() {
  SessionDefinition d;
  d.name = "ergometer-calibration";
  d.description =
      "Signal calibration of the virtual motorised ergometer (thesis 5.4.1): motor moment with the 4 kg "
      "weight, "
      "static compensation, moment limits, cadence reference; writes summary.json, logs and report.html";
  d.run = run;
  return d;
}

}  // namespace fesctl::sessions
