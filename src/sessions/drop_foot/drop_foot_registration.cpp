#include "fesctl/sessions/drop_foot/drop_foot_registration.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_config.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_session.hpp"
#include "fesctl/sessions/drop_foot/foot_devices.hpp"

namespace fesctl::sessions {

namespace {

/// The options of this session beyond the shared ones: overrides of the file.
struct DropFootOverrides {
  std::optional<double> lambda;
  std::optional<int> strides;
  std::optional<double> first_level;
  std::optional<double> high_angle_weight;
};

SessionOutcome run_drop_foot(const SessionRequest& request, const DropFootOverrides& o) {
  DropFootConfig config = load_drop_foot_config(request.config_path);
  if (o.lambda) {
    config.learning.learning_matrix = "diagonal";
    config.learning.lambda = *o.lambda;
  }
  if (o.strides) config.strides = *o.strides;
  if (o.first_level) config.first_profile.level = *o.first_level;
  if (o.high_angle_weight) config.learning.high_angle_weight = *o.high_angle_weight;
  if (request.seed) {
    config.seed = *request.seed;
    config.foot.seed = static_cast<unsigned>(*request.seed);
  }
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("after command-line overrides: ") + e.what());
  }
  // real devices: every check of the spec against the file before a port opens
  std::unique_ptr<OpenedFootDevices> hardware;
  if (request.devices != "sim") hardware = open_foot_devices(config, request.devices);
  std::filesystem::create_directories(request.out_dir);
  SessionLog log(request.out_dir + "/session.log", request.progress);
  if (hardware) {
    log.line(fmt::format(
        "devices {}: {} mA, u in [0, 1] -> pulse width {} .. {} us, pitch {} .. {} deg -> y in [0, 1]",
        request.devices, config.calibration.current_mA, config.calibration.pulse_width_min_us,
        config.calibration.pulse_width_max_us, config.geometry.pitch_min_deg, config.geometry.pitch_max_deg));
  }
  const DropFootResult result = [&] {
    if (!hardware) return run_drop_foot_session(config, request.out_dir + "/loop");
    FootDevices view = hardware->view();
    return run_drop_foot_session(config, view, request.out_dir + "/loop");
  }();
  const DropFootOutputs outputs =
      write_drop_foot_outputs(result, config, request.out_dir, {"drop-foot-ilc", request.command}, request.plots);

  const DropFootIdentified& m = result.model;
  log.line(fmt::format("identified G = q^-{} ({}) / ({}), fit {:.1f} % on {} samples", m.nk, fmt::join(m.num, " "),
                       fmt::join(m.den, " "), m.fit_percent, m.samples));
  if (!m.acceptance.accepted) {
    log.line("REFUSED: " + m.acceptance.refusal + "; no design, no learning strides");
    log.line("wrote " + request.out_dir + "/summary.json");
    SessionOutcome refused;
    refused.document = outputs.document;
    refused.summary_path = request.out_dir + "/summary.json";
    refused.exit = SessionExit::model_refused;
    refused.message =
        "error: model refused, no learning: " + m.acceptance.refusal + "; see " + refused.summary_path;
    return refused;
  }
  const DropFootDesign& d = result.design;
  log.line(fmt::format(
      "design: {} L (lambda {}, l1 {}, l2 {}), phase lead {}, gamma = {:.4f} "
      "(L_diag: best lambda {:.3f}, gamma {:.3f}, monotone up to {:.3f})",
      d.learning_matrix, d.lambda, d.l1, d.l2, d.phase_lead, d.gamma, d.best_lambda, d.best_gamma, d.monotone_lambda_max));
  log.line("stride  n_j  ||H e||_1  ||e||_1 (MPL)");
  for (const DropFootStride& s : result.strides) {
    log.line(fmt::format("{:6d}  {:3d}  {:9.3f}  {:9.3f}", s.stride, s.pass_length, s.error_l1_measured, s.error_l1_mpl));
  }
  log.line(fmt::format("full pass length {} first reached in stride {}, kept from stride {}",
                       result.full_pass_length, result.first_full_stride(), result.full_from_stride()));
  if (result.full_pass_condition) {
    const ilc::FullPassCondition& f = *result.full_pass_condition;
    log.line(fmt::format(
        "full-pass condition (footnote 3): Delta = {:.4f} (k = {}), delta_y bound {:.4f} (plant "
        "alone {:.4f}), "
        "measured {:.4f}, gamma = {:.4f}, min_k r(k) - c(k+1) - delta_k = {:.4f}: {} by the bound, {} "
        "by the record",
        f.margin.delta, f.margin.sample, f.bound.fall, f.bound_plant_only.fall,
        f.record ? f.record->fall : 0.0, f.gamma, f.margin_after_fall, f.holds_by_bound() ? "holds" : "fails",
        f.holds_by_record().value_or(false) ? "holds" : "fails"));
  }
  std::string wrote = "wrote " + request.out_dir + "/summary.json";
  for (const std::string& f : outputs.figures) wrote += ", " + f;
  log.line(wrote);

  SessionOutcome out;
  out.document = outputs.document;
  out.summary_path = request.out_dir + "/summary.json";
  return out;
}

}  // namespace

SessionDefinition drop_foot_ilc_session() {
  auto overrides = std::make_shared<DropFootOverrides>();
  SessionDefinition d;
  d.name = "drop-foot-ilc";
  d.description =
      "Drop-foot ILC with variable pass length on the virtual foot or on a stimulator + foot-pitch sensor "
      "(--devices rehastim2:PORT+razor_imu:PORT); writes summary.json, strides.csv and figures";
  d.add_options = [overrides](CLI::App& cmd) {
    cmd.add_option("--lambda", overrides->lambda, "diagonal learning gain (overrides the file)");
    cmd.add_option("--strides", overrides->strides, "number of learning strides (overrides the file)");
    cmd.add_option("--first-level", overrides->first_level, "level of the trapezoid first profile (overrides the file)");
    cmd.add_option("--high-angle-weight", overrides->high_angle_weight,
                   "asymmetric law: weight of too-high angles in [0, 1] (overrides the file)");
  };
  d.run = [overrides](const SessionRequest& request) { return run_drop_foot(request, *overrides); };
  return d;
}

}  // namespace fesctl::sessions
