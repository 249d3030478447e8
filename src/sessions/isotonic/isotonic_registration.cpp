#include "fesctl/sessions/isotonic/isotonic_registration.hpp"

#include "fesctl/sessions/isotonic/isotonic_config.hpp"
#include "fesctl/sessions/isotonic/isotonic_session.hpp"

namespace fesctl::sessions {

namespace {

SessionOutcome run_isotonic(const SessionRequest& request) {
  IsotonicConfig config = load_isotonic_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  SessionDevices devices = open_isotonic_devices(config, request.devices);
  IsotonicSessionOptions options;
  options.out_dir = request.out_dir;
  options.progress = request.progress;
  options.plots = request.plots;
  options.stop_flag = request.stop_flag;
  options.command = request.command;
  IsotonicSessionResult r = run_isotonic_session(config, devices, options);
  SessionOutcome out;
  out.document = std::move(r.document);
  out.summary_path = r.summary_path;
  out.report_path = r.report_path;
  if (request.stop_flag != nullptr && request.stop_flag->load()) {
    out.exit = SessionExit::operator_stop;
    out.message = "stopped by the operator (stimulation stopped; summary and report written)";
  } else if (!r.prbs_completed) {
    out.exit = SessionExit::trial_stopped;
    out.message = "error: Test PRBS was stopped (" + r.prbs_stop_reason + "), nothing to identify; see " + r.summary_path;
  } else if (!r.model_accepted) {
    out.exit = SessionExit::model_refused;
    out.message =
        "error: model refused, no controller designed: " + r.model_refusal + "; see " + r.summary_path;
  } else if (!r.design_accepted) {
    out.exit = SessionExit::design_refused;
    out.message = "error: the controller design failed its margins: " + r.design_refusal;
  } else if (!r.all_trials_completed) {
    out.exit = SessionExit::trial_stopped;
    out.message = "warning: a test was stopped by the safety supervisor (see summary.json stop_reasons)";
  }
  return out;
}

}  // namespace

SessionDefinition isotonic_cadence_session() {
  SessionDefinition d;
  d.name = "isotonic-cadence";
  d.description =
      "Cadence control on an isotonic trainer: Test PRBS, identification, LQG design with S_d, Tests CT and DR "
      "(and the same without S_d); writes summary.json, logs and report.html";
  d.run = run_isotonic;
  return d;
}

}  // namespace fesctl::sessions
