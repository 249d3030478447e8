#include "fesctl/sessions/knee/knee_registration.hpp"

#include <complex>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/sessions/knee/knee_config.hpp"
#include "fesctl/sessions/knee/knee_session.hpp"

namespace fesctl::sessions {

namespace {

std::string pole_pair(const std::vector<std::complex<double>>& z) {
  if (z.empty()) return "none";
  return fmt::format("{:.4f} {:+.4f}j", z[0].real(), std::abs(z[0].imag()));
}

SessionOutcome run_knee(const SessionRequest& request) {
  if (request.devices != "sim") {
    throw std::invalid_argument(fmt::format(
        "--devices {}: the knee session runs on the virtual knee only (--devices sim)", request.devices));
  }
  KneeSessionConfig config = load_knee_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  config.validate();
  std::filesystem::create_directories(request.out_dir);
  SessionLog log(request.out_dir + "/session.log", request.progress);
  KneeSessionResult result = run_knee_session(config, request.out_dir + "/logs");
  result.header.command = request.command;
  const nlohmann::json document = write_knee_outputs(result, config, request.out_dir, request.plots);

  const KneeIdentifiedModel& m = result.model;
  log.line(fmt::format("operating point: Theta {:g} at {:.1f} us ({} mA); static angle at 500 us {:.3f}",
                       result.ramp.operating_angle, result.ramp.operating_pulse_width_us,
                       result.ramp.current_mA, result.ramp.angle_at_max_pulse_width));
  log.line(fmt::format(
      "ARX 2/0/2: b0 {:.6g}, a1 {:.4f}, a2 {:.4f}; poles {}; DC gain {:.6f}/us; validation fit {:.1f} %",
      m.B[0], m.A[1], m.A[2], pole_pair(m.poles), m.dc_gain, m.fit_validation_percent));
  log.line(fmt::format(
      "plant linearised at {:g}: poles {}; DC gain {:.6f}/us (model (14): 0.6050 +0.2097j, 0.002767)",
      result.linearisation.angle, pole_pair(result.linearisation.poles), result.linearisation.dc_gain));
  for (const KneeControllerDesign& d : result.designs)
    log.line(fmt::format("{}: gain margin {:.2f} (on (14) {:.2f}), phase margin {:.1f} deg (on (14) {:.1f})",
                         d.name, d.margins.gain, d.margins_model14.gain, d.margins.phase_deg,
                         d.margins_model14.phase_deg));
  std::string holds;
  for (const KneeHold& h : result.tracking.holds)
    holds += fmt::format("{}{:g}: {:.4f} / {:.3f}", holds.empty() ? "" : ", ", h.angle, h.rms_error,
                         h.peak_to_peak);
  log.line("C1 holds (Theta: RMS error / peak-to-peak over the last seconds): " + holds);
  log.line(fmt::format(
      "C1 tracking: RMS error {:.4f}; disturbances: largest deviation {:.3f}, {} saturated samples",
      result.tracking.rms_error, result.disturbance.largest_deviation, result.disturbance.saturated_samples));
  log.line(fmt::format(
      "low extension Theta {:g}: C2 {} (peak-to-peak {:.3f}), C3 {} (peak-to-peak {:.3f}, RMS {:.4f})",
      result.low_extension_angle, result.low_c2.stable ? "stable" : "not stable", result.low_c2.peak_to_peak,
      result.low_c3.stable ? "stable" : "not stable", result.low_c3.peak_to_peak, result.low_c3.rms_error));
  log.line("wrote " + request.out_dir + "/summary.json, " + result.report_path);

  SessionOutcome out;
  out.document = document;
  out.summary_path = request.out_dir + "/summary.json";
  out.report_path = result.report_path;
  return out;
}

}  // namespace

SessionDefinition knee_session() {
  SessionDefinition d;
  d.name = "knee";
  d.description =
      "Knee-angle control (IFAC 2000) on the virtual knee: ramp, PRBS and ARX, C1-C3, Figs. 4-7; "
      "writes summary.json, logs/*.csv, plots and report.html";
  d.run = [](const SessionRequest& request) { return run_knee(request); };
  return d;
}

}  // namespace fesctl::sessions
