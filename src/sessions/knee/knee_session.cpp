#include "fesctl/sessions/knee/knee_session.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "fesctl/control/rst.hpp"
#include "fesctl/design/design.hpp"
#include "fesctl/ident/arx.hpp"
#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/validation.hpp"
#include "fesctl/plants/knee_experiments.hpp"
#include "fesctl/plants/knee_model.hpp"
#include "fesctl/runtime/signal_recorder.hpp"

namespace fesctl::sessions {

namespace {

std::size_t samples_of(double seconds, double Ts_s) {
  return static_cast<std::size_t>(std::lround(seconds / Ts_s));
}

/// A run's journal: one CSV row per sample (t_s, reference, angle, pulse_width_us,
/// external_moment_Nm), flushed every second of run time.
class KneeJournal {
 public:
  KneeJournal(const std::string& dir, const std::string& name, std::size_t rows,
              std::vector<std::string>& paths) {
    if (dir.empty()) return;
    runtime::RecorderOptions o;
    o.csv_path = dir + "/" + name + ".csv";
    o.capacity_rows = rows;
    o.wait_when_full = true;  // the knee runs in simulated time only: no deadline to keep
    recorder_ = std::make_unique<runtime::SignalRecorder>(
        std::vector<std::string>{"t_s", "reference", "angle", "pulse_width_us", "external_moment_Nm"}, o);
    paths.push_back(o.csv_path);
  }
  void append(double t_s, double reference, double angle, double pulse_width_us, double moment_Nm) {
    if (!recorder_) return;
    const std::array<double, 5> row{t_s, reference, angle, pulse_width_us, moment_Nm};
    recorder_->append(row);
  }
  /// For run_knee_closed_loop: journals the sample just recorded.
  std::function<void(const simulation::KneeLoopRecord&)> sink() {
    if (!recorder_) return {};
    return [this](const simulation::KneeLoopRecord& r) {
      const std::size_t k = r.angle.size() - 1;
      append(static_cast<double>(k) * r.Ts_s, r.reference[k], r.angle[k], r.pulse_width_us[k],
             r.external_moment_Nm[k]);
    };
  }
  void close() {
    if (recorder_) recorder_->close();
  }

 private:
  std::unique_ptr<runtime::SignalRecorder> recorder_;
};

void journal_open_loop(const std::string& dir, const std::string& name, const plants::KneeRecord& rec,
                       std::vector<std::string>& paths) {
  KneeJournal j(dir, name, rec.angle.size(), paths);
  for (std::size_t k = 0; k < rec.angle.size(); ++k)
    j.append(static_cast<double>(k) * rec.Ts_s, std::nan(""), rec.angle[k], rec.pulse_width_us[k],
             rec.external_moment_Nm.empty() ? 0.0 : rec.external_moment_Nm[k]);
  j.close();
}

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double s = 0.0;
  for (std::size_t k = from; k < to; ++k) s += v[k];
  return s / static_cast<double>(std::max<std::size_t>(1, to - from));
}

// ARX on the estimation part; the simulation fit on the validation part, simulated over the
// whole (detrended) record so the validation part starts from the right state.
struct ArxFit {
  ident::Estimate estimate;
  std::vector<double> simulated;
  double fit_validation_percent = 0.0;
};
ArxFit fit_arx(const std::vector<double>& u, const std::vector<double>& y, std::size_t n_est, double Ts_s,
               int na, int nb, int nk) {
  ident::ModelOrders orders;
  orders.na = na;
  orders.nb = nb;
  orders.nk = nk;
  const ident::Dataset est(std::vector<double>(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(n_est)),
                           std::vector<double>(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n_est)),
                           Ts_s);
  ArxFit f{ident::arx(est, orders), {}, 0.0};
  f.simulated = f.estimate.model.simulate(u);
  const std::vector<double> yv(y.begin() + static_cast<std::ptrdiff_t>(n_est), y.end());
  const std::vector<double> sv(f.simulated.begin() + static_cast<std::ptrdiff_t>(n_est), f.simulated.end());
  f.fit_validation_percent = ident::fit_percent(yv, sv);
  return f;
}

KneeIdentifiedModel identify(const KneeSessionConfig& c, const plants::KneeParameters& p, double u_s) {
  const auto& s = c.prbs;
  ident::PrbsOptions o;
  o.samples = static_cast<int>(samples_of(s.duration_s, p.Ts_s));
  o.hold_samples = s.hold_samples;
  o.mean = u_s;
  o.amplitude = s.amplitude_us;
  plants::VirtualKnee knee(p, c.seed);
  const plants::KneeRecord rec = plants::run_knee_prbs(knee, u_s, ident::prbs(o), s.settle_s);
  const std::size_t n = rec.angle.size();
  const auto n_est =
      n - static_cast<std::size_t>(std::lround(s.validation_fraction * static_cast<double>(n)));
  // detrend with the estimation part's means (the operating point)
  const double mu = mean(rec.pulse_width_us, 0, n_est), my = mean(rec.angle, 0, n_est);
  std::vector<double> u(n), y(n);
  for (std::size_t k = 0; k < n; ++k) {
    u[k] = rec.pulse_width_us[k] - mu;
    y[k] = rec.angle[k] - my;
  }
  KneeIdentifiedModel m;
  const ArxFit chosen = fit_arx(u, y, n_est, p.Ts_s, 2, 0, 2);  // §4: na = 2, nb = 0, nk = 2
  const ident::PolynomialModel& pm = chosen.estimate.model;
  m.A = pm.A.coefficient_vector();
  m.B = pm.B.coefficient_vector();
  m.nk = pm.nk;
  const model::TransferFunction G = pm.plant();
  m.poles = G.poles();
  m.dc_gain = G.dc_gain();
  m.fit_estimation_percent = chosen.estimate.fit_percent;
  m.fit_validation_percent = chosen.fit_validation_percent;
  m.estimation_samples = static_cast<int>(n_est);
  m.validation_samples = static_cast<int>(n - n_est);
  for (int na = 1; na <= s.max_na; ++na)
    for (int nb = 0; nb <= 1; ++nb)
      for (int nk = 1; nk <= 3; ++nk) {
        const ArxFit f = fit_arx(u, y, n_est, p.Ts_s, na, nb, nk);
        m.order_comparison.push_back({na, nb, nk, f.fit_validation_percent, f.estimate.loss});
      }
  for (std::size_t k = 0; k < n; ++k) {
    m.t_s.push_back(static_cast<double>(k) * p.Ts_s);
    m.angle_simulated.push_back(chosen.simulated[k] + my);
  }
  m.pulse_width_us = rec.pulse_width_us;
  m.angle = rec.angle;
  return m;
}

// Table 1: pole placement, A+ = A (plant poles cancelled), B+ = 1, integral action, complete
// separation, k_p on S and T, pulse-width limits with the observer anti-windup.
design::DesignSpec table1_spec(const KneeControllerSettings& s) {
  design::DesignSpec spec;
  spec.method = design::Method::pole_placement;
  spec.Rd = {design::WeightingFactor::integrator()};
  spec.cancel = design::Cancellation::poles;
  spec.separation = design::Separation::complete;
  spec.closed_loop_rise_time_s = s.closed_loop_rise_time_s;
  spec.reference_rise_time_s = s.reference_rise_time_s;
  spec.gain_scale = s.gain_scale;
  spec.u_min = 0.0;
  spec.u_max = s.u_max_us;
  return spec;
}

KneeControllerDesign design_knee_controller(const std::string& name, const KneeControllerSettings& s,
                                            const model::TransferFunction& identified) {
  // model (14): 0.0005534 q^-2 / (1 - 1.21 q^-1 + 0.41 q^-2)
  const model::TransferFunction model14(poly::Polynomial({0.0005534}), poly::Polynomial({1.0, -1.21, 0.41}),
                                        2, identified.Ts_s());
  const design::DesignSpec spec = table1_spec(s);
  const design::Design on_identified = design::design_controller(identified, spec);
  const design::Design on_model14 = design::design_controller(model14, spec);
  if (!on_identified.analysis || !on_model14.analysis)
    throw std::runtime_error("design of " + name + ": no analysis of the designed loop");
  KneeControllerDesign d;
  d.name = name;
  d.settings = s;
  d.margins = on_identified.analysis->margins;
  d.stable = on_identified.analysis->stable;
  d.margins_model14 = on_model14.analysis->margins;
  d.stable_model14 = on_model14.analysis->stable;
  d.rst = on_identified.rst;
  return d;
}

std::vector<double> sampled(const runtime::StepSchedule& s, double duration_s, double Ts_s) {
  std::vector<double> v(samples_of(duration_s, Ts_s));
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = s.value_at(static_cast<double>(k) * Ts_s);
  return v;
}

simulation::KneeLoopRecord closed_loop(const plants::KneeParameters& p, const KneeSessionConfig& c,
                                       const design::RstPolynomials& rst, const std::vector<double>& r,
                                       const std::vector<double>& m, const std::string& dir,
                                       const std::string& name, std::vector<std::string>& journals) {
  plants::VirtualKnee knee(p, c.seed);
  control::Rst controller(rst);
  KneeJournal journal(dir, name, r.size(), journals);
  simulation::KneeLoopRecord rec = simulation::run_knee_closed_loop(knee, controller, r, m, journal.sink());
  journal.close();
  return rec;
}

KneeLowExtensionRun low_extension_run(const plants::KneeParameters& p, const KneeSessionConfig& c,
                                      const design::RstPolynomials& rst, const std::string& dir,
                                      const std::string& name, std::vector<std::string>& journals) {
  const auto& t = c.low_extension;
  std::vector<double> r(samples_of(t.duration_s, p.Ts_s), t.angle);
  std::fill_n(r.begin(), std::min(r.size(), samples_of(t.start_s, p.Ts_s)), c.ramp.operating_angle);
  KneeLowExtensionRun run;
  run.run = closed_loop(p, c, rst, r, {}, dir, name, journals);
  const simulation::KneeOscillation o =
      simulation::knee_oscillation(run.run, t.duration_s - t.judge_window_s, t.duration_s);
  run.peak_to_peak = o.peak_to_peak;
  run.growth = o.growth;
  run.rms_error = o.rms_error;
  run.saturated_samples = run.run.saturated_samples;
  // judged from the run: a sustained or grown oscillation larger than the bound is not stable
  run.stable = o.peak_to_peak <= t.max_peak_to_peak;
  return run;
}

}  // namespace

KneeSessionResult run_knee_session(const KneeSessionConfig& config, const std::string& journal_dir) {
  config.validate();
  const KneeSessionConfig& c = config;
  const plants::KneeParameters p = plants::knee_preset(c.knee);
  if (!journal_dir.empty()) std::filesystem::create_directories(journal_dir);
  KneeSessionResult result;

  // 1. static ramp, static curve, operating point (§2.1)
  {
    plants::VirtualKnee knee(p, c.seed);
    const plants::KneeRecord ramp = plants::run_knee_ramp(knee, c.ramp.duration_s);
    journal_open_loop(journal_dir, "ramp", ramp, result.journals);
    const plants::KneeOperatingPoint op =
        plants::knee_operating_point_from_ramp(ramp, c.ramp.operating_angle);
    KneeRampResult& r = result.ramp;
    r.current_mA = p.current_mA;
    r.operating_angle = op.angle;
    r.operating_pulse_width_us = op.pulse_width_us;
    for (std::size_t k = 0; k < ramp.angle.size(); ++k) r.t_s.push_back(static_cast<double>(k) * ramp.Ts_s);
    r.pulse_width_us = ramp.pulse_width_us;
    r.angle = ramp.angle;
    for (double pw = 0.0; pw <= p.max_pulse_width_us + 1e-9; pw += 10.0)
      r.static_pulse_width_us.push_back(pw);
    r.static_angle = plants::knee_static_curve(p, r.static_pulse_width_us);
    r.angle_at_max_pulse_width = r.static_angle.back();
  }

  // 2. PRBS, ARX 2/0/2, order comparison (§2.1, §4)
  result.model = identify(c, p, result.ramp.operating_pulse_width_us);
  {
    plants::KneeRecord prbs;
    prbs.Ts_s = p.Ts_s;
    prbs.pulse_width_us = result.model.pulse_width_us;
    prbs.angle = result.model.angle;
    journal_open_loop(journal_dir, "prbs", prbs, result.journals);
  }
  const plants::KneeLinearisation lin = plants::linearise_knee(p, c.ramp.operating_angle);
  result.linearisation = {
      lin.angle,           lin.pulse_width_us, {lin.dominant_poles[0], lin.dominant_poles[1]},
      lin.plant.dc_gain(), lin.damping_ratio,  lin.natural_frequency_rad_s};

  // 3. C1-C3 on the identified model (Table 1), margins also on model (14)
  const model::TransferFunction identified(poly::Polynomial(result.model.B), poly::Polynomial(result.model.A),
                                           result.model.nk, p.Ts_s);
  result.designs.push_back(design_knee_controller("C1", c.c1, identified));
  result.designs.push_back(design_knee_controller("C2", c.c2, identified));
  result.designs.push_back(design_knee_controller("C3", c.c3, identified));
  const design::RstPolynomials& c1 = result.designs[0].rst;

  // 4a. tracking test of C1 (Fig. 4); y_m is the nominal loop's response (the filtered reference)
  {
    KneeTrackingResult& t = result.tracking;
    const std::vector<double> r = sampled(c.tracking.reference, c.tracking.duration_s, p.Ts_s);
    t.run = closed_loop(p, c, c1, r, {}, journal_dir, "tracking_c1", result.journals);
    const design::ClosedLoop nominal(identified, c1);
    const model::TransferFunction Tr(identified.B() * c1.T, nominal.characteristic(), identified.nk(),
                                     p.Ts_s);
    std::vector<double> dr(r.size());
    for (std::size_t k = 0; k < r.size(); ++k) dr[k] = r[k] - r[0];
    t.desired = Tr.simulate(dr);
    double sum = 0.0;
    for (std::size_t k = 0; k < r.size(); ++k) {
      t.desired[k] += r[0];
      const double e = t.desired[k] - t.run.angle[k];
      sum += e * e;
      t.max_abs_error = std::max(t.max_abs_error, std::abs(e));
    }
    t.rms_error = std::sqrt(sum / static_cast<double>(r.size()));
    std::vector<double> ends;  // each hold ends at the next step or at the end of the test
    for (const runtime::Step& s : c.tracking.reference.steps()) ends.push_back(s.t_s);
    ends.push_back(c.tracking.duration_s);
    double begin = 0.0;
    for (double end : ends) {
      const double from = std::max(begin, end - c.tracking.hold_window_s);
      if (end - from >= 4.0 * p.Ts_s) {
        const simulation::KneeOscillation o = simulation::knee_oscillation(t.run, from, end);
        t.holds.push_back({c.tracking.reference.value_at(from), o.rms_error, o.peak_to_peak});
      }
      begin = end;
    }
  }

  // 4b. disturbance test of C1 (Fig. 5)
  {
    KneeDisturbanceResult& d = result.disturbance;
    const std::vector<double> r(samples_of(c.disturbance.duration_s, p.Ts_s), c.disturbance.angle);
    const std::vector<double> m = sampled(c.disturbance.external_moment_Nm, c.disturbance.duration_s, p.Ts_s);
    d.run = closed_loop(p, c, c1, r, m, journal_dir, "disturbance_c1", result.journals);
    for (std::size_t k = 0; k < r.size(); ++k)
      d.largest_deviation = std::max(d.largest_deviation, std::abs(r[k] - d.run.angle[k]));
    d.saturated_samples = d.run.saturated_samples;
    const std::size_t last = std::min(r.size(), samples_of(1.0, p.Ts_s));
    double sum = 0.0;
    for (std::size_t k = r.size() - last; k < r.size(); ++k) sum += std::abs(r[k] - d.run.angle[k]);
    d.final_error = sum / static_cast<double>(std::max<std::size_t>(1, last));
  }

  // 4c. C2 (Fig. 6) and C3 (Fig. 7) at low extension
  result.low_extension_angle = c.low_extension.angle;
  result.low_c2 =
      low_extension_run(p, c, result.designs[1].rst, journal_dir, "low_extension_c2", result.journals);
  result.low_c3 =
      low_extension_run(p, c, result.designs[2].rst, journal_dir, "low_extension_c3", result.journals);
  return result;
}

}  // namespace fesctl::sessions
