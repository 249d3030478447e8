#include "fesctl/sessions/motor_cadence/motor_cadence_session.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/design/design_json.hpp"
#include "fesctl/design/design_spec_toml.hpp"
#include "fesctl/ident/identify.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/sessions/motor_cadence/motor_commands.hpp"

namespace fesctl::sessions {

namespace {

ErgometerRigSettings rig_settings(const MotorCadenceConfig& c) {
  ErgometerRigSettings s;
  s.subject = c.subject;
  s.seed = c.seed;
  s.tick_s = 1e-3 * c.loop.tick_ms;
  s.controller_every_ticks = c.loop.controller_every_ticks;
  s.stimulation_every_ticks = c.loop.stimulation_every_ticks;
  s.onset_ramp_pulses = c.loop.onset_ramp_pulses;
  s.max_pulse_width_us = c.loop.max_pulse_width_us;
  s.max_cadence_rpm = c.loop.max_cadence_rpm;
  return s;
}

double relative(double value, double reference) { return (value - reference) / std::abs(reference); }

runtime::StepSchedule test_c_pulse_widths(const MotorTestC& c) {
  return runtime::StepSchedule(
      0.0, {{c.stimulation_start_s, c.pulse_width_us}, {c.raise_at_s, c.raised_pulse_width_us}});
}

nlohmann::json optional_int(const std::optional<int>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json MotorModel::to_json() const {
  return {
      {"A", A},
      {"B", B},
      {"C", C},
      {"nk", nk},
      {"Ts_s", Ts_s},
      {"dc_gain", dc_gain},
      {"time_constant_s", time_constant_s},
      {"fit_percent", fit_percent},
      {"converged", converged},
      {"termination", termination},
      {"cadence_signal", cadence_signal},
      {"from_ekf_cadence", {{"A", ekf_cadence_A}, {"B", ekf_cadence_B}, {"dc_gain", ekf_cadence_dc_gain}}},
      {"compared_with_5_34",
       {{"a1_relative", a1_relative_to_5_34},
        {"b0_relative", b0_relative_to_5_34},
        {"dc_gain_relative_to_formula_0_593", dc_gain_relative_to_5_34},
        {"dc_gain_relative_to_printed_1_16", dc_gain_relative_to_printed}}}};
}

nlohmann::json MotorDesignResult::to_json() const {
  const design::Analysis& a = *design.analysis;
  nlohmann::json margins = design::to_json(a.margins);  // an unbounded margin as null
  if (a.max_sensitivity_with_repetitive)
    margins["max_sensitivity_with_repetitive"] = *a.max_sensitivity_with_repetitive;
  nlohmann::json rep = {{"period_samples", period_samples},
                        {"periods_to_10pct", optional_int(periods_to_10pct)},
                        {"gain", design.spec.repetitive ? design.spec.repetitive->gain : 0.0}};
  if (a.repetitive_stability) rep["stable_2_68"] = a.repetitive_stability->stable;
  return {{"margins", margins},
          {"repetitive", rep},
          {"stable", a.stable},
          {"accepted", violations.empty()},
          {"violations", violations}};
}

nlohmann::json MotorTestCResult::to_json() const {
  return {{"cadence_variation_rpm",
           {{"builtin", cadence_variation_rpm.builtin},
            {"feedback_only", cadence_variation_rpm.feedback_only},
            {"with_repetitive", cadence_variation_rpm.with_repetitive}}},
          {"cadence_amplitude_rpm",
           {{"builtin", cadence_amplitude_rpm.builtin},
            {"feedback_only", cadence_amplitude_rpm.feedback_only},
            {"with_repetitive", cadence_amplitude_rpm.with_repetitive}}},
          {"periodic_variation_rpm",
           {{"builtin", periodic_variation_rpm.builtin},
            {"feedback_only", periodic_variation_rpm.feedback_only},
            {"with_repetitive", periodic_variation_rpm.with_repetitive}}},
          {"periods_to_10pct_measured", optional_int(periods_to_10pct_measured)},
          {"periodic_amplitude_rpm", periodic_amplitude_rpm},
          {"nonperiodic_std_rpm", nonperiodic_std_rpm},
          {"disturbance_torque_Nm", disturbance_torque_Nm},
          {"with_repetitive_after_raise_rpm", with_repetitive_after_raise_rpm},
          {"mean_cadence_rpm", mean_cadence_rpm},
          {"completed", completed},
          {"stop_reason", stop_reason}};
}

nlohmann::json MotorTestDResult::to_json() const {
  return {{"reference_rpm", reference_rpm},
          {"changed_reference_rpm", changed_reference_rpm},
          {"period_samples_before", period_samples_before},
          {"period_samples_after", period_samples_after},
          {"max_period_samples", max_period_samples},
          {"redesigns", redesigns},
          {"redesign_time_s", redesign_time_s},
          {"duty_step_at_change_percent", duty_step_at_change_percent},
          {"largest_duty_step_before_percent", largest_duty_step_before_percent},
          {"cadence_variation_before_rpm", cadence_variation_before_rpm},
          {"cadence_variation_after_rpm", cadence_variation_after_rpm},
          {"periodic_variation_before_rpm", periodic_variation_before_rpm},
          {"periodic_variation_after_rpm", periodic_variation_after_rpm},
          {"mean_cadence_after_rpm", mean_cadence_after_rpm},
          {"completed", completed},
          {"stop_reason", stop_reason}};
}

nlohmann::json MotorCadenceResult::to_json() const {
  nlohmann::json j;
  header.add_to(j);
  j["config"] = config;
  j["model"] = model.to_json();
  if (design) j["design"] = design->to_json();
  if (test_c) j["test_c"] = test_c->to_json();
  if (test_d) j["test_d"] = test_d->to_json();
  j["loop_timing"] = loop_timing;
  return j;
}

MotorModel run_motor_identification(const MotorCadenceConfig& c) {
  ErgometerRig rig(rig_settings(c), ergometer_pattern(c.subject));
  rig.start(0.0, c.prbs.initial_cadence_rpm);
  rig.duty_cycle_mode();
  ident::PrbsOptions po;
  po.samples = c.prbs.samples;
  po.hold_samples = c.prbs.hold_samples;
  po.mean = c.prbs.mean_percent;
  po.amplitude = c.prbs.amplitude_percent;
  po.seed = static_cast<std::uint32_t>(1 + c.seed % 1000);
  DutySequence prbs(ident::prbs(po));
  ErgometerPhase phase;
  phase.duration_s = c.prbs.samples * c.controller_Ts_s();
  phase.motor = &prbs;
  ErgometerTrace trace;
  const ErgometerPhaseResult run = rig.run(phase, trace);
  if (!run.completed)
    throw std::runtime_error("Test PRBS was stopped (" + run.stop_reason + "): nothing to identify");

  const double Ts = c.controller_Ts_s();
  // The device's own cadence samples (k^_omega omega_T, 20 ms): (5.34) is the device's
  // core. The EKF's cadence (what the controller sees) adds the filter of its random-walk
  // model, R_w = 0.1 rpm^2 per 5 ms: a lag that a first-order model folds into its pole
  // (docs/ergometer-control.md); that fit is reported beside it.
  const ident::Dataset data(trace.duty_percent, trace.sensed_cadence_rpm, Ts, {"duty_cycle", "%"},
                            {"cadence", "rpm"});
  const ident::Dataset data_ekf(trace.duty_percent, trace.cadence_rpm, Ts, {"duty_cycle", "%"},
                                {"cadence", "rpm"});
  ident::IdentifyOptions o;
  o.structure = ident::ModelStructure::armax;
  o.orders.na = c.identification.na;
  o.orders.nb = c.identification.nb;
  o.orders.nc = c.identification.nc;
  o.orders.nk = c.identification.nk;
  o.detrend = ident::Detrend::mean;
  o.transient_s = c.prbs.trim_start_s;
  const ident::Identification id = ident::identify(data, o);
  const ident::PolynomialModel& pm = id.estimate.model;
  const ident::Identification id_ekf = ident::identify(data_ekf, o);

  MotorModel m;
  m.cadence_signal = "device";
  m.ekf_cadence_A = id_ekf.estimate.model.A.coefficient_vector();
  m.ekf_cadence_B = id_ekf.estimate.model.B.coefficient_vector();
  m.ekf_cadence_dc_gain = id_ekf.estimate.model.plant().dc_gain();
  m.A = pm.A.coefficient_vector();
  m.B = pm.B.coefficient_vector();
  m.C = pm.C.coefficient_vector();
  m.nk = pm.nk;
  m.Ts_s = Ts;
  m.dc_gain = pm.plant().dc_gain();
  m.time_constant_s = m.A.size() == 2 && m.A[1] < 0.0 ? -Ts / std::log(-m.A[1]) : 0.0;
  m.fit_percent = id.estimate.fit_percent;
  m.converged = id.estimate.converged;
  m.termination = ident::to_string(id.estimate.termination);
  if (m.A.size() > 1) m.a1_relative_to_5_34 = relative(m.A[1], ThesisMotorModel::a1);
  m.b0_relative_to_5_34 = relative(m.B[0], ThesisMotorModel::b0);
  m.dc_gain_relative_to_5_34 = relative(m.dc_gain, ThesisMotorModel::dc_gain_rpm_per_percent());
  m.dc_gain_relative_to_printed = relative(m.dc_gain, ThesisMotorModel::printed_dc_gain_rpm_per_percent);
  // the record after the cut, with the model's simulated response (trends restored)
  const std::size_t first = static_cast<std::size_t>(std::lround(c.prbs.trim_start_s / Ts));
  std::vector<double> u;
  for (std::size_t i = first; i < trace.size(); ++i) {
    m.t_s.push_back(trace.t_s[i]);
    m.u_percent.push_back(trace.duty_percent[i]);
    m.y_rpm.push_back(trace.sensed_cadence_rpm[i]);
    u.push_back(trace.duty_percent[i] - id.input_trend.at(static_cast<double>(i - first)));
  }
  const std::vector<double> ys = pm.simulate(u);
  for (std::size_t i = 0; i < ys.size(); ++i)
    m.y_simulated_rpm.push_back(ys[i] + id.output_trend.at(static_cast<double>(i)));
  return m;
}

MotorDesignResult design_motor_controller(const MotorCadenceConfig& c, const MotorModel& m) {
  design::DesignProblem problem = design::load_design_problem(c.design_path());
  if (!problem.spec.repetitive) {
    throw std::invalid_argument(fmt::format("design_file = '{}': has no [repetitive] table", c.design_file));
  }
  const double Ts = c.controller_Ts_s();
  // (5.33): N = floor(1 / (omega_r t_s)), omega_r in revolutions per second
  const int N = period_samples_5_33(c.test_c.reference_rpm, Ts);
  problem.spec.repetitive->period_samples = N;
  const model::TransferFunction plant(poly::Polynomial(m.B), poly::Polynomial(m.A), m.nk, Ts);
  MotorDesignResult r(design::design_controller(plant, problem.spec));
  r.period_samples = N;
  r.periods_to_10pct = r.design.analysis->periods_to_10pct;
  r.violations = design::margin_violations(*r.design.analysis);
  return r;
}

std::optional<int> measured_periods_to_10pct(const ErgometerTrace& trace, int N, double switch_on_s,
                                             double window_s, double until_s,
                                             std::vector<double>& amplitudes) {
  amplitudes.clear();
  const auto amplitude_at = [&](std::size_t i0) {
    // |first harmonic| and |second harmonic| of e = y - r over one period (DFT bins 1, 2)
    std::complex<double> c1, c2;
    for (int k = 0; k < N; ++k) {
      const double e = trace.cadence_rpm[i0 + k] - trace.reference_rpm[i0 + k];
      const double ph = 2.0 * std::numbers::pi * k / N;
      c1 += e * std::polar(1.0, -ph);
      c2 += e * std::polar(1.0, -2.0 * ph);
    }
    return 2.0 / N * std::sqrt(std::norm(c1) + std::norm(c2));
  };
  std::size_t on = 0;
  while (on < trace.size() && trace.t_s[on] < switch_on_s) ++on;
  const auto n = static_cast<std::size_t>(N);
  double baseline = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    if (trace.t_s[i] < switch_on_s - window_s) continue;
    if (i + n > on) break;
    baseline += amplitude_at(i);
    ++count;
    i += n - 1;
  }
  if (count == 0 || !(baseline > 0.0)) return std::nullopt;
  baseline /= count;
  // the mean over three consecutive periods, so that one noisy period neither ends nor
  // fakes the absorption
  std::optional<int> first_below;
  for (std::size_t p = 0; on + (p + 1) * n <= trace.size() && trace.t_s[on + (p + 1) * n - 1] < until_s;
       ++p) {
    amplitudes.push_back(amplitude_at(on + p * n));
    if (p < 2 || first_below) continue;
    const double smoothed = (amplitudes[p] + amplitudes[p - 1] + amplitudes[p - 2]) / 3.0;
    if (smoothed <= 0.1 * baseline) first_below = static_cast<int>(p) + 1;
  }
  return first_below;
}

namespace {

/// The mean waveform of the whole periods of N samples in [from_s, to_s), the periods
/// used and the index of the first.
struct PeriodMean {
  std::vector<double> mean;
  int periods = 0;
  std::size_t first = 0;
};

PeriodMean period_mean(const std::vector<double>& t_s, const std::vector<double>& values, int period_samples,
                       double from_s, double to_s) {
  PeriodMean r;
  std::size_t i0 = 0;
  while (i0 < t_s.size() && t_s[i0] < from_s) ++i0;
  r.first = i0;
  const auto n = static_cast<std::size_t>(period_samples);
  r.mean.assign(n, 0.0);
  for (std::size_t i = i0; i + n <= t_s.size() && t_s[i + n - 1] < to_s; i += n) {
    for (std::size_t k = 0; k < n; ++k) r.mean[k] += values[i + k];
    ++r.periods;
  }
  for (double& x : r.mean) x /= std::max(1, r.periods);
  return r;
}

}  // namespace

double nonperiodic_std(const std::vector<double>& t_s, const std::vector<double>& values, int period_samples,
                       double from_s, double to_s) {
  const PeriodMean m = period_mean(t_s, values, period_samples, from_s, to_s);
  const auto n = static_cast<std::size_t>(period_samples);
  double s2 = 0.0;
  for (std::size_t p = 0; p < static_cast<std::size_t>(m.periods); ++p) {
    for (std::size_t k = 0; k < n; ++k) {
      const double e = values[m.first + p * n + k] - m.mean[k];
      s2 += e * e;
    }
  }
  return m.periods > 0 ? std::sqrt(s2 / (static_cast<double>(m.periods) * static_cast<double>(n))) : 0.0;
}

double periodic_peak_to_peak(const std::vector<double>& t_s, const std::vector<double>& values,
                             int period_samples, double from_s, double to_s) {
  const PeriodMean m = period_mean(t_s, values, period_samples, from_s, to_s);
  if (m.periods == 0) return 0.0;
  const auto [lo, hi] = std::minmax_element(m.mean.begin(), m.mean.end());
  return *hi - *lo;
}

MotorTestCResult run_test_c(const MotorCadenceConfig& c, const MotorDesignResult& d, nlohmann::json* timing) {
  const MotorTestC& tc = c.test_c;
  const runtime::StepSchedule pulse_widths = test_c_pulse_widths(tc);
  MotorTestCResult r;
  r.switch_on_s = tc.repetitive_on_s;
  {
    ErgometerRig rig(rig_settings(c), ergometer_pattern(c.subject, {stim::MuscleGroup::quadriceps}));
    rig.start(0.0, tc.reference_rpm);
    rig.duty_cycle_mode();
    SwitchedRst controller(d.design.feedback_rst, d.design.rst, tc.repetitive_on_s);
    const double gain = d.design.plant.dc_gain();
    controller.reset(gain > 0.0 ? tc.reference_rpm / gain : 0.0, tc.reference_rpm, tc.reference_rpm);
    ErgometerPhase phase;
    phase.duration_s = tc.duration_s;
    phase.motor = &controller;
    phase.pulse_width_us = &pulse_widths;
    phase.reference_rpm = tc.reference_rpm;
    const ErgometerPhaseResult run = rig.run(phase, r.customised);
    r.completed = run.completed;
    r.stop_reason = run.stop_reason;
    if (timing != nullptr) *timing = timing_to_json(rig.timing());
  }
  if (c.compare_builtin) {
    ErgometerRig rig(rig_settings(c), ergometer_pattern(c.subject, {stim::MuscleGroup::quadriceps}));
    rig.start(0.0, tc.reference_rpm);
    rig.isokinetic(tc.reference_rpm);
    ErgometerPhase phase;
    phase.duration_s = tc.duration_s;
    phase.pulse_width_us = &pulse_widths;
    phase.reference_rpm = tc.reference_rpm;
    const ErgometerPhaseResult run = rig.run(phase, r.builtin);
    r.completed = r.completed && run.completed;
    if (!run.completed) r.stop_reason = "builtin: " + run.stop_reason;
  }
  const ErgometerTrace& t = r.customised;
  const double on = tc.repetitive_on_s, raise = tc.raise_at_s, w = tc.window_s;
  r.cadence_variation_rpm.feedback_only = peak_to_peak(t.t_s, t.cadence_rpm, on - w, on);
  r.cadence_variation_rpm.with_repetitive = peak_to_peak(t.t_s, t.cadence_rpm, raise - w, raise);
  r.cadence_variation_rpm.builtin = peak_to_peak(r.builtin.t_s, r.builtin.cadence_rpm, on - w, on);
  r.cadence_amplitude_rpm = {0.5 * r.cadence_variation_rpm.builtin,
                             0.5 * r.cadence_variation_rpm.feedback_only,
                             0.5 * r.cadence_variation_rpm.with_repetitive};
  r.with_repetitive_after_raise_rpm =
      peak_to_peak(t.t_s, t.cadence_rpm, tc.duration_s - w, tc.duration_s + 1.0);
  r.disturbance_torque_Nm = peak_to_peak(t.t_s, t.active_torque_Nm, on - w, on);
  r.mean_cadence_rpm = window_mean(t.t_s, t.cadence_rpm, raise - w, raise);
  const int N = d.period_samples;
  r.periodic_variation_rpm.feedback_only = periodic_peak_to_peak(t.t_s, t.cadence_rpm, N, on - w, on);
  r.periodic_variation_rpm.with_repetitive = periodic_peak_to_peak(t.t_s, t.cadence_rpm, N, raise - w, raise);
  r.periodic_variation_rpm.builtin =
      periodic_peak_to_peak(r.builtin.t_s, r.builtin.cadence_rpm, N, on - w, on);
  r.nonperiodic_std_rpm = nonperiodic_std(t.t_s, t.cadence_rpm, N, raise - w, raise);
  r.periods_to_10pct_measured =
      measured_periods_to_10pct(t, d.period_samples, on, w, raise, r.periodic_amplitude_rpm);
  return r;
}

MotorTestDResult run_test_d(const MotorCadenceConfig& c, const MotorDesignResult& d) {
  const MotorTestC& tc = c.test_c;
  const MotorTestD& td = c.test_d;
  const double Ts = c.controller_Ts_s();
  MotorTestDResult r;
  r.reference_rpm = tc.reference_rpm;
  r.changed_reference_rpm = td.changed_reference_rpm;
  r.period_samples_before = d.period_samples;
  r.period_samples_after = period_samples_5_33(td.changed_reference_rpm, Ts);
  r.max_period_samples = period_samples_5_33(td.lowest_reference_rpm, Ts);
  const runtime::StepSchedule pulse_widths(0.0, {{tc.stimulation_start_s, tc.pulse_width_us}});
  ErgometerRig rig(rig_settings(c), ergometer_pattern(c.subject, {stim::MuscleGroup::quadriceps}));
  rig.start(0.0, tc.reference_rpm);
  rig.duty_cycle_mode();
  PeriodTrackingRepetitive controller(
      control::prepare_repetitive_rst_law(d.design.feedback_rst, *d.design.repetitive), r.max_period_samples,
      Ts, tc.reference_rpm);
  const double gain = d.design.plant.dc_gain();
  controller.reset(gain > 0.0 ? tc.reference_rpm / gain : 0.0, tc.reference_rpm, tc.reference_rpm);
  ErgometerPhase before;
  before.duration_s = td.change_at_s;
  before.motor = &controller;
  before.pulse_width_us = &pulse_widths;
  before.reference_rpm = tc.reference_rpm;
  ErgometerPhaseResult run = rig.run(before, r.trace);
  const std::size_t change_row = r.trace.size();
  if (run.completed) {
    ErgometerPhase after = before;
    after.duration_s = td.duration_s - td.change_at_s;
    after.reference_rpm = td.changed_reference_rpm;
    run = rig.run(after, r.trace);
  }
  r.completed = run.completed;
  r.stop_reason = run.stop_reason;
  r.redesigns = controller.redesigns();
  r.redesign_time_s = controller.last_redesign_s();
  const ErgometerTrace& t = r.trace;
  const double on = td.change_at_s, w = tc.window_s, end = td.duration_s;
  if (change_row > 0 && change_row < t.size())
    r.duty_step_at_change_percent = std::abs(t.duty_percent[change_row] - t.duty_percent[change_row - 1]);
  for (std::size_t i = 1; i < change_row; ++i) {
    if (t.t_s[i - 1] >= on - w)
      r.largest_duty_step_before_percent =
          std::max(r.largest_duty_step_before_percent, std::abs(t.duty_percent[i] - t.duty_percent[i - 1]));
  }
  r.cadence_variation_before_rpm = peak_to_peak(t.t_s, t.cadence_rpm, on - w, on);
  r.cadence_variation_after_rpm = peak_to_peak(t.t_s, t.cadence_rpm, end - w, end + 1.0);
  r.periodic_variation_before_rpm =
      periodic_peak_to_peak(t.t_s, t.cadence_rpm, r.period_samples_before, on - w, on);
  r.periodic_variation_after_rpm =
      periodic_peak_to_peak(t.t_s, t.cadence_rpm, r.period_samples_after, end - w, end + 1.0);
  r.mean_cadence_after_rpm = window_mean(t.t_s, t.cadence_rpm, end - w, end + 1.0);
  return r;
}

namespace {

SessionOutcome run_motor_cadence(const SessionRequest& request) {
  MotorCadenceConfig config = load_motor_cadence_config(request.config_path);
  if (request.seed) config.seed = *request.seed;
  if (request.devices != "sim") {
    throw std::invalid_argument(
        fmt::format("--devices = '{}': the motor-cadence session runs on the virtual motorised ergometer "
                    "only (--devices sim)",
                    request.devices));
  }
  design::load_design_problem(config.design_path());  // every input checked before the first test
  std::filesystem::create_directories(request.out_dir);
  SessionLog log(request.out_dir + "/session.log", request.progress);
  MotorCadenceResult result;
  result.header.command = request.command;
  result.config = motor_cadence_config_to_json(config);
  SessionOutcome out;
  out.summary_path = request.out_dir + "/summary.json";

  log.line("Test PRBS: duty cycle " + fmt::format("{} +- {} %, {} samples", config.prbs.mean_percent,
                                                  config.prbs.amplitude_percent, config.prbs.samples));
  result.model = run_motor_identification(config);
  log.line(fmt::format(
      "model: {:.4f} q^-{} / (1 {:+.4f} q^-1), DC gain {:.3f} rpm/% ((5.34): 0.593, printed 1.16)",
      result.model.B[0], result.model.nk, result.model.A.size() > 1 ? result.model.A[1] : 0.0,
      result.model.dc_gain));
  result.design.emplace(design_motor_controller(config, result.model));
  const MotorDesignResult& d = *result.design;
  log.line(fmt::format("design: N = {}, periods to 10 % {}, max|S| {:.2f}", d.period_samples,
                       d.periods_to_10pct ? std::to_string(*d.periods_to_10pct) : "never",
                       d.design.analysis->margins.max_sensitivity));
  if (!d.violations.empty()) {
    out.exit = SessionExit::design_refused;
    out.message = "error: the controller design failed its margins: " + d.violations.front();
  } else if (request.stop_flag == nullptr || !request.stop_flag->load()) {
    result.test_c.emplace(run_test_c(config, d, &result.loop_timing));
    const MotorTestCResult& c = *result.test_c;
    log.line(
        fmt::format("Test C: cadence variation built-in {:.2f}, feedback {:.2f}, with plug-in {:.2f} rpm; "
                    "periods to 10 % {}",
                    c.cadence_variation_rpm.builtin, c.cadence_variation_rpm.feedback_only,
                    c.cadence_variation_rpm.with_repetitive,
                    c.periods_to_10pct_measured ? std::to_string(*c.periods_to_10pct_measured) : "never"));
    if (!c.completed) {
      out.exit = SessionExit::trial_stopped;
      out.message = "warning: Test C was stopped (" + c.stop_reason + ")";
    }
    if (config.test_d.duration_s > 0.0 && (request.stop_flag == nullptr || !request.stop_flag->load())) {
      result.test_d.emplace(run_test_d(config, d));
      const MotorTestDResult& td = *result.test_d;
      log.line(fmt::format(
          "Test D: {} -> {} rpm, N {} -> {} (redesign {:.1f} us); variation before {:.2f}, "
          "after {:.2f} rpm",
          td.reference_rpm, td.changed_reference_rpm, td.period_samples_before, td.period_samples_after,
          1e6 * td.redesign_time_s, td.cadence_variation_before_rpm, td.cadence_variation_after_rpm));
      if (!td.completed && out.exit == SessionExit::ok) {
        out.exit = SessionExit::trial_stopped;
        out.message = "warning: Test D was stopped (" + td.stop_reason + ")";
      }
    }
  }
  if (request.stop_flag != nullptr && request.stop_flag->load()) {
    out.exit = SessionExit::operator_stop;
    out.message = "stopped by the operator (summary written)";
  }
  std::filesystem::create_directories(request.out_dir + "/logs");
  if (result.test_c) {
    write_trace_csv(result.test_c->customised, request.out_dir + "/logs/test_c.csv");
    if (config.compare_builtin)
      write_trace_csv(result.test_c->builtin, request.out_dir + "/logs/test_c_builtin.csv");
  }
  if (result.test_d) write_trace_csv(result.test_d->trace, request.out_dir + "/logs/test_d.csv");
  out.document = result.to_json();
  write_summary(out.document, out.summary_path);
  out.report_path = write_motor_cadence_report(result, request.out_dir, request.plots);
  return out;
}

}  // namespace

SessionDefinition motor_cadence_session() {
  SessionDefinition d;
  d.name = "motor-cadence";
  d.description =
      "Customised motor cadence controller on the virtual motorised ergometer (thesis 5.7): Test PRBS on the "
      "duty "
      "cycle, ARMAX, pole placement + plug-in repetitive control, Test C against the built-in controller";
  d.run = run_motor_cadence;
  return d;
}

}  // namespace fesctl::sessions
