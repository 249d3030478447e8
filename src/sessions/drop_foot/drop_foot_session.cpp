#include "fesctl/sessions/drop_foot/drop_foot_session.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "fesctl/ident/arx.hpp"
#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/pem.hpp"
#include "fesctl/ilc/convergence.hpp"
#include "fesctl/ilc/full_pass_condition.hpp"
#include "fesctl/ilc/learner.hpp"
#include "fesctl/ilc/learning_matrices.hpp"
#include "fesctl/ilc/lifted_model.hpp"
#include "fesctl/ilc/q_filter.hpp"
#include "fesctl/plants/foot_model.hpp"
#include "fesctl/runtime/signal_recorder.hpp"
#include "fesctl/sessions/drop_foot/foot_commands.hpp"
#include "fesctl/sessions/drop_foot/foot_rig.hpp"
#include "fesctl/sessions/drop_foot/simulated_foot_devices.hpp"

namespace fesctl::sessions {

int DropFootResult::first_full_stride() const {
  for (const DropFootStride& s : strides)
    if (s.pass_length == full_pass_length) return s.stride;
  return 0;
}

int DropFootResult::full_from_stride() const {
  int from = 0;
  for (const DropFootStride& s : strides) {
    if (s.pass_length != full_pass_length)
      from = 0;
    else if (from == 0)
      from = s.stride;
  }
  return from;
}

namespace {

int samples_of(double seconds, double Ts_s) {
  return static_cast<int>(std::lround(seconds / Ts_s));
}

// Trapezoid over the profile window (§3, first profile).
std::vector<double> trapezoid(const TrapezoidProfile& p, int n, double Ts_s) {
  const int rise = std::max(samples_of(p.rise_s, Ts_s), 1);
  const int fall = std::max(samples_of(p.fall_s, Ts_s), 1);
  std::vector<double> u(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double up = std::min(1.0, static_cast<double>(i + 1) / rise);
    const double down = std::min(1.0, static_cast<double>(n - i) / fall);
    u[static_cast<std::size_t>(i)] = p.level * std::min(up, down);
  }
  return u;
}

// The identification profiles (§4), each one run of the loop: 1 s at rest, then per
// profile a stride (its trapezoid with random steps, then stance). All random numbers are
// drawn before the runs, in the order the profiles are applied.
DropFootIdentified identify(SimulatedFootWorld* world, FootRig& rig, const DropFootConfig& c,
                            std::mt19937_64& rng) {
  const double Ts = c.foot.Ts_s;
  const int n = c.swing.pass_length;
  const auto& id = c.identification;
  std::uniform_real_distribution<double> step(-id.excitation, id.excitation);
  std::uniform_real_distribution<double> jitter(-c.swing.stance_jitter_s, c.swing.stance_jitter_s);
  std::vector<std::vector<double>> runs;
  runs.emplace_back(static_cast<std::size_t>(samples_of(1.0, Ts)), 0.0);  // at rest
  for (int p = 0; p < id.profiles; ++p) {
    const double level =
        id.profiles == 1 ? id.level_min
                         : id.level_min + (id.level_max - id.level_min) * p / (id.profiles - 1.0);
    TrapezoidProfile shape;  // typical profile: 0.2 s rise, 0.1 s fall
    shape.level = level;
    shape.rise_s = 0.2;
    shape.fall_s = 0.1;
    std::vector<double> u = trapezoid(shape, n, Ts);
    double offset = 0.0;
    for (int i = 0; i < n; ++i) {
      if (i % 3 == 0) offset = step(rng);
      double& value = u[static_cast<std::size_t>(i)];
      value = std::clamp(value + (value > 0.0 ? offset : 0.0), 0.0, 1.0);
    }
    const int stance = samples_of(c.swing.stance_s + jitter(rng), Ts) + n / 2;
    u.resize(u.size() + static_cast<std::size_t>(std::max(stance, 0)), 0.0);
    runs.push_back(std::move(u));
  }
  std::size_t capacity = 0;
  for (const auto& r : runs) capacity = std::max(capacity, r.size());
  RecordedSequenceCommand command(capacity, kFootFullScalePulseWidthUs);
  std::vector<double> all_u, all_y;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (r > 0 && world != nullptr) world->begin_stride();
    command.prepare(runs[r]);
    rig.run_stride(command, command.periods(), nullptr);
    all_u.insert(all_u.end(), command.applied_u().begin(), command.applied_u().end());
    all_y.insert(all_y.end(), command.measured().begin(), command.measured().end());
  }
  const ident::Dataset data(all_u, all_y, Ts, {"pulse_width", "normalised"},
                            {"pitch", "normalised"});
  DropFootIdentified best;
  double best_loss = std::numeric_limits<double>::infinity();
  for (int nk = id.nk_min; nk <= id.nk_max; ++nk) {
    ident::ModelOrders orders;
    orders.nb = id.nb;
    orders.nk = nk;
    ident::Estimate e;
    if (id.method == "arx") {
      orders.na = id.na;
      e = ident::arx(data, orders);
    } else {
      orders.nf = id.na;
      e = ident::oe(data, orders);
    }
    if (e.loss < best_loss) {
      best_loss = e.loss;
      best.num = e.model.B.coefficient_vector();
      best.den = id.method == "arx" ? e.model.A.coefficient_vector() : e.model.F.coefficient_vector();
      best.nk = nk;
      best.fit_percent = e.fit_percent;
      best.converged = e.converged;
      best.termination = e.termination;
      best.termination_detail = e.termination_detail;
    }
  }
  best.samples = static_cast<int>(data.size());
  best.acceptance = judge_model(best.converged, best.termination, best.termination_detail, best.fit_percent,
                                "identification record (all profiles)", id.min_fit_percent,
                                fmt::format("the identified model (nk = {})", best.nk));
  return best;
}

}  // namespace

DropFootResult run_drop_foot_session(const DropFootConfig& config, const std::string& loop_log_dir) {
  config.validate();
  plants::FootParameters foot_parameters = config.foot;
  foot_parameters.seed = static_cast<unsigned>(config.seed);
  SimulatedFootWorld world(foot_parameters);
  // Identification and every stride are runs of the runtime loop on the foot's stimulator
  // and pitch sensor; on hardware the same rig gets the real devices.
  SimulatedFootStimulator stimulator(world);
  SimulatedFootPitchSensor pitch_sensor(world);
  FootWorldClock clock(world);
  FootDevices devices{stimulator, pitch_sensor, clock, &world, "sim"};
  return run_drop_foot_session(config, devices, loop_log_dir);
}

DropFootResult run_drop_foot_session(const DropFootConfig& config, FootDevices& devices,
                                     const std::string& loop_log_dir) {
  config.validate();
  const DropFootConfig& c = config;
  const double Ts = c.foot.Ts_s;
  const int n = c.swing.pass_length;
  std::mt19937_64 rng(c.seed * 7919u + 17u);
  SimulatedFootWorld* world = devices.world;
  FootRigSettings rig_settings;
  rig_settings.Ts_s = Ts;
  rig_settings.safety.max_pulse_width_us = kFootFullScalePulseWidthUs;  // u <= 1, as the foot clips
  if (world == nullptr) rig_settings.current_mA = c.calibration.current_mA;  // §3: 20 mA
  FootRig rig(devices.stimulator, devices.pitch_sensor, devices.clock, rig_settings);

  DropFootResult result;
  result.simulated = world != nullptr;
  result.devices = devices.spec;
  result.full_pass_length = n;
  result.reference = c.reference.samples(n);
  result.toe_contact_curve = c.geometry.toe_contact_curve(n);

  // 1. identification from typical profiles (§4)
  result.model = identify(world, rig, c, rng);
  result.stages.completed("identification_profiles", true);
  if (!result.model.acceptance.accepted) {
    result.stages.record("identification", false, StageStatus::refused, result.model.acceptance.refusal);
    result.stages.not_run("design", false, "the identified model was refused");
    result.stages.not_run("learning", true, "the identified model was refused");
    return result;
  }
  result.stages.completed("identification", false);
  const model::TransferFunction G(poly::Polynomial(result.model.num),
                                  poly::Polynomial(result.model.den), result.model.nk, Ts);

  // 2. design
  DropFootDesign& d = result.design;
  d.phase_lead = c.learning.phase_lead >= 0 ? c.learning.phase_lead : ilc::relative_degree(G);
  const Eigen::MatrixXd P = ilc::lifted_matrix(G, n, d.phase_lead);
  const ilc::DiagonalGainDesign diag = ilc::design_diagonal_gain(P);
  d.best_lambda = diag.best_lambda;
  d.best_gamma = diag.best_gamma;
  d.monotone_lambda_max = diag.monotone_lambda_max;
  d.learning_matrix = c.learning.learning_matrix;
  Eigen::MatrixXd L;
  if (d.learning_matrix == "diagonal") {
    d.lambda = c.learning.lambda;
    L = ilc::diagonal_learning_matrix(n, d.lambda);
  } else if (d.learning_matrix == "inversion") {
    d.l1 = c.learning.l1;
    d.l2 = c.learning.l2;
    if (d.l1 == 0.0 && d.l2 == 0.0) {
      std::vector<double> l1s, l2s;
      for (int i = 0; i <= 100; ++i) l1s.push_back(0.5 + 0.01 * i);
      for (int i = 0; i <= 120; ++i) l2s.push_back(-0.04 + 0.0005 * i);
      const ilc::InversionGainDesign inv = ilc::design_inversion_gain(P, l1s, l2s);
      d.l1 = inv.l1;
      d.l2 = inv.l2;
    }
    L = ilc::inversion_learning_matrix(n, d.l1, d.l2);
  } else {
    L = ilc::model_inverse(P);
  }
  d.gamma = ilc::convergence_gamma(P, L);
  d.gamma_2norm = ilc::convergence_gamma_2norm(P, L);
  Eigen::MatrixXd Q;
  if (c.learning.q_filter == "identity") {
    Q = ilc::identity_q_filter(n);
  } else {
    ilc::QFilterOptions q;
    q.order = c.learning.q_order;
    q.cutoff_hz = c.learning.q_cutoff_hz;
    q.sample_rate_hz = 1.0 / Ts;
    q.edge = c.learning.q_edge == "row_normalised" ? ilc::QEdge::row_normalised
                                                    : ilc::QEdge::truncated;
    Q = ilc::zero_phase_q_filter(n, q);
  }

  result.stages.completed("design", false);

  // 3. learning strides from the trapezoid first profile (§3, §5)
  const std::vector<double> first = trapezoid(c.first_profile, n, Ts);
  ilc::LearnerOptions options;
  options.high_angle_weight = c.learning.high_angle_weight;
  ilc::VariablePassLengthLearner learner(
      L, Q, Eigen::Map<const Eigen::VectorXd>(result.reference.data(), n),
      Eigen::Map<const Eigen::VectorXd>(first.data(), n), options);
  std::uniform_real_distribution<double> jitter(-c.swing.stance_jitter_s, c.swing.stance_jitter_s);
  const int phi = d.phase_lead;
  IlcStrideCommand command(result.toe_contact_curve, kFootFullScalePulseWidthUs);
  if (!loop_log_dir.empty()) std::filesystem::create_directories(loop_log_dir);
  for (int j = 1; j <= c.strides; ++j) {
    DropFootStride s;
    s.stride = j;
    const Eigen::VectorXd& u = learner.profile();
    s.profile.assign(u.data(), u.data() + n);
    // u_j(i + 1) = u(i + 1 - phi). The window ends phi samples before the swing does; the
    // last value is held until heel strike, since the real delay may be shorter than phi.
    const auto profile_at = [&](int i) { return i < n ? u(i) : u(n - 1); };
    if (world != nullptr) world->begin_stride();
    const int stance = std::max(samples_of(c.swing.stance_s + jitter(rng), Ts), phi);
    command.prepare(s.profile, stance, phi);
    std::unique_ptr<runtime::SignalRecorder> recorder;
    if (!loop_log_dir.empty()) {
      runtime::RecorderOptions ro;
      ro.csv_path = fmt::format("{}/stride_{:02d}.csv", loop_log_dir, j);
      ro.capacity_rows = static_cast<std::size_t>(command.periods()) + 1;
      ro.wait_when_full = world != nullptr;  // simulated time: a complete journal instead
      recorder = std::make_unique<runtime::SignalRecorder>(runtime::CadenceLoop::channel_names(1), ro);
    }
    rig.run_stride(command, command.periods(), recorder.get());
    if (recorder) recorder->close();
    const std::span<const double> measured = command.measured();
    s.pass_length = static_cast<int>(measured.size());
    s.angle_measured.assign(measured.begin(), measured.end());
    if (world != nullptr) {
      // Simulation only: the same stride replayed without the abort (same state and noise)
      // gives the maximum-pass-length error.
      plants::VirtualFoot mpl_foot = world->stride_start();
      for (int k = 0; k < stance - phi; ++k) mpl_foot.step(0.0);
      for (int i = 0; i < phi; ++i) mpl_foot.step(profile_at(i));
      for (int k = 1; k <= n; ++k) s.angle_mpl.push_back(mpl_foot.step(profile_at(phi + k - 1)));
      for (int k = 0; k < n; ++k) {
        const double e =
            result.reference[static_cast<std::size_t>(k)] - s.angle_mpl[static_cast<std::size_t>(k)];
        s.error_l1_mpl += std::abs(e);
      }
      s.fatigue = world->foot().fatigue();
    }
    learner.learn(s.angle_measured);
    s.error_l1_measured = learner.last_error_l1();
    result.strides.push_back(std::move(s));
  }
  result.stages.completed("learning", true);
  // the full-pass condition (§2.2, footnote 3), delta_y bounded by P and Q and measured
  std::vector<std::vector<double>> passes;
  passes.reserve(result.strides.size());
  for (const DropFootStride& s : result.strides) passes.push_back(s.angle_measured);
  result.full_pass_condition = ilc::full_pass_condition(P, L, Q, result.reference, result.toe_contact_curve,
                                                        passes, options.u_min, options.u_max);
  return result;
}

}  // namespace fesctl::sessions
