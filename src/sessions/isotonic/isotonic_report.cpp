#include "fesctl/sessions/isotonic/isotonic_report.hpp"

#include <cmath>

#include <fmt/format.h>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"

namespace fesctl::sessions {

namespace {

using report::Figure;
using report::Panel;
using report::Series;

constexpr const char* kBlue = "#1f5fa8";
constexpr const char* kRed = "#c0392b";
constexpr const char* kGrey = "#555555";
constexpr const char* kGreen = "#2e8b57";
constexpr const char* kOrange = "#e67e22";

Series series(std::string title, std::vector<double> x, std::vector<double> y, const char* color,
              std::string style = "lines", bool dashed = false) {
  Series s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.style = std::move(style);
  s.dashed = dashed;
  s.line_width = 1.3;
  return s;
}

/// Leaves out the final (stop) tick so plots do not end in a spurious drop to 0 us.
std::vector<double> body(const std::vector<double>& x) {
  return x.size() > 1 ? std::vector<double>(x.begin(), x.end() - 1) : x;
}

Figure test_figure(const std::string& name, const TrialRecord& r, bool with_reference, bool with_resistance) {
  Figure f;
  f.name = name;
  f.height_px = 300;
  Panel cad;
  cad.title = "cadence";
  cad.ylabel = "cadence [rpm]";
  cad.series.push_back(series("measured", body(r.t_s), body(r.cadence_rpm), kBlue));
  if (with_reference) cad.series.push_back(series("reference", body(r.t_s), body(r.reference_rpm), kRed, "steps", true));
  f.panels.push_back(cad);
  Panel pw;
  pw.title = "pulse width (all channels)";
  pw.ylabel = "pulse width [us]";
  pw.xlabel = with_resistance ? "" : "time [s]";
  pw.series.push_back(series("w", body(r.t_s), body(r.pulse_width_us), kGreen));
  f.panels.push_back(pw);
  if (with_resistance) {
    Panel res;
    res.title = "trainer resistance";
    res.ylabel = "resistance [N m s/rad]";
    res.xlabel = "time [s]";
    res.series.push_back(series("R", body(r.t_s), body(r.resistance), kGrey, "steps"));
    f.panels.push_back(res);
  }
  return f;
}

std::string num(double v, const char* spec = "{:.3g}") {
  if (std::isnan(v)) return "n/a";
  return fmt::format(fmt::runtime(spec), v);
}

std::string poly_text(const std::vector<double>& coeffs) {
  std::string s;
  for (std::size_t i = 0; i < coeffs.size(); ++i) {
    const double c = coeffs[i];
    if (i == 0) s += fmt::format("{:.6g}", c);
    else s += fmt::format(" {} {:.6g} q^-{}", c < 0 ? "-" : "+", std::abs(c), i);
  }
  return s;
}

/// The table rows of a closed-loop trial: how it ended, the RMS and steady-state errors
/// and the pulse-width range.
template <class Evaluation>
void add_error_rows(std::vector<std::pair<std::string, std::string>>& kv, const Evaluation& e) {
  kv.push_back({"RMS error", num(e.rms_error_rpm) + " rpm (ripple averaged: " + num(e.rms_error_smoothed_rpm) + " rpm)"});
  kv.push_back({"steady-state error", num(e.steady_state_error_rpm) + " rpm"});
  kv.push_back({"pulse width range",
                num(e.pulse_width_range_us.first, "{:.0f}") + " .. " + num(e.pulse_width_range_us.second, "{:.0f}") + " us"});
}

std::string end_text(const TrialOutcome& o) {
  if (o.completed) return "completed";
  for (const TrialOutcome::Event& e : o.stop_events) {
    if (e.reason == o.stop_reason && !e.detail.empty())
      return "stopped: " + o.stop_reason + " (" + e.detail + ")";
  }
  return "stopped: " + o.stop_reason;
}

}  // namespace

std::string write_isotonic_report(const IsotonicSummary& sum, const IsotonicTrials& trials, const IsotonicConfig& cfg,
                                  const std::string& out_dir, bool plots) {
  const bool draw = plots && report::gnuplot_available();
  report::HtmlReport html(fmt::format("Isotonic cadence control — subject {}", cfg.subject));
  html.paragraph(fmt::format(
      "Session of Schauer et al. (at 2002 §3-4) and Schauer's thesis §6.3 on devices '{}', seed {}, "
      "sample time {} s. Test PRBS → identification → LQG design (R_d = Δ, S_d at {} rpm) → Tests CT and DR, "
      "and the same tests with a controller designed without S_d.",
      sum.devices, cfg.seed, cfg.Ts_s(), cfg.design.sd_cadence_rpm));
  const auto stop_reasons = sum.stop_reasons();
  // what did not run, or did not complete, and why (the summary's "stages")
  for (const StageRecord& s : sum.stages.stages()) {
    if (s.status != StageStatus::completed) {
      html.warning(
          fmt::format("{} {}: {}", s.is_test ? "Test " + s.stage : s.stage, to_string(s.status), s.detail));
    }
  }
  std::string figures_failed;
  const auto figure = [&](const Figure& f, const std::string& caption) {
    if (!draw) return;
    const std::string path = out_dir + "/plots/" + f.name + ".svg";
    try {
      report::render_figure(f, path, "svg");
      html.figure(path, caption);
    } catch (const std::exception& e) {
      figures_failed += std::string(e.what()) + "\n";
    }
  };
  if (!draw) html.warning("gnuplot is not installed: the report has no figures (apt-get install gnuplot-nox).");

  // --- identification
  html.heading("1. Test PRBS and identification");
  if (sum.model) {
    const IdentificationResult& id = *sum.model;
    Figure f;
    f.name = "prbs_identification";
    f.height_px = 320;
    Panel cad;
    cad.title = "Test PRBS: measured cadence and model responses (Bild 9)";
    cad.ylabel = "cadence [rpm]";
    cad.series.push_back(series("measured", id.t_s, id.y_rpm, kBlue));
    const char* colors[] = {kRed, kOrange, kGreen, kGrey, kGrey};
    for (std::size_t i = 0; i < id.candidates.size(); ++i) {
      const CandidateModel& c = id.candidates[i];
      cad.series.push_back(series(fmt::format("deg F = {} ({:.1f} %)", c.den_degree, c.fit_validation_percent), id.t_s,
                                  c.response, colors[i % 5], "lines", i != id.chosen));
    }
    f.panels.push_back(cad);
    Panel pw;
    pw.title = "stimulation input";
    pw.ylabel = "pulse width [us]";
    pw.xlabel = "time [s]";
    pw.series.push_back(series("w", id.t_s, id.u_us, kGreen, "steps"));
    f.panels.push_back(pw);
    figure(f, "Test PRBS: cadence with the deterministic responses of the deg F = 1, 2, 3 models (seed 000 Bild 9).");
    Figure d;
    d.name = "delay_correlation";
    d.height_px = 260;
    Panel p;
    p.title = "cross-correlation of the prewhitened input and output";
    p.xlabel = "lag [samples]";
    p.ylabel = "r(k)";
    std::vector<double> lags, bound, nbound;
    for (std::size_t k = 0; k < id.delay_correlation.size(); ++k) {
      lags.push_back(static_cast<double>(k));
      bound.push_back(id.delay_bound);
      nbound.push_back(-id.delay_bound);
    }
    p.series.push_back(series("r(k)", lags, id.delay_correlation, kBlue, "impulses"));
    p.series.push_back(series("confidence bound", lags, bound, kRed, "lines", true));
    p.series.push_back(series("", lags, nbound, kRed, "lines", true));
    d.panels.push_back(p);
    figure(d, fmt::format("Correlation analysis for the delay: nk = {}.", id.nk));
    html.key_values(
        {{"model", fmt::format("q^-{} ({}) / ({})", id.nk, poly_text(id.plant.B().coefficient_vector()),
                               poly_text(id.plant.A().coefficient_vector()))},
         {"DC gain", num(id.dc_gain_rpm_per_us) + " rpm/us"},
         {"time constant", num(id.time_constant_s) + " s"},
         {"rise time (10-90 %)", num(id.rise_time_s) + " s"},
         {"seed 000 Table 2 for comparison",
          "M1: 0.0035 q^-3/(1 - 0.985 q^-1), 0.23 rpm/us, 7.29 s; "
          "M2: 0.0039 q^-3/(1 - 0.968 q^-1), 0.12 rpm/us"}});
    std::vector<std::vector<std::string>> rows;
    for (const CandidateModel& c : id.candidates) {
      rows.push_back({std::to_string(c.den_degree), fmt::format("{:.2f}", c.fit_validation_percent),
                      fmt::format("{:.2f}", c.fit_estimation_percent), &c == &id.candidates[id.chosen] ? "chosen" : ""});
    }
    html.table({"deg F", "fit validation [%]", "fit estimation [%]", ""}, rows);
  }

  // --- design
  html.heading("2. Controller design and analysis");
  if (sum.with_sd) {
    Figure f;
    f.name = "bode_closed_loop";
    f.height_px = 330;
    Panel p;
    p.title = "closed loop with S_d (Bild 12)";
    p.xlabel = "";
    p.ylabel = "magnitude [dB]";
    p.log_x = true;
    p.x_markers = {sum.with_sd->omega_d_rad_s};
    const BodeData& b = sum.with_sd->bode;
    p.series.push_back(series("S", b.w_rad_s, b.S_dB, kBlue, "lines", true));
    p.series.push_back(series("T", b.w_rad_s, b.T_dB, kRed));
    p.series.push_back(series("R (reference → cadence)", b.w_rad_s, b.R_dB, kGreen));
    f.panels.push_back(p);
    Panel w;
    w.title = "W: output disturbance → pulse width";
    w.xlabel = "frequency [rad/s]";
    w.ylabel = "|W| [dB us/rpm]";
    w.log_x = true;
    w.x_markers = {sum.with_sd->omega_d_rad_s};
    w.series.push_back(series("W with S_d", b.w_rad_s, b.W_dB, kOrange));
    if (sum.without_sd) w.series.push_back(series("W without S_d", sum.without_sd->bode.w_rad_s, sum.without_sd->bode.W_dB, kGrey, "lines", true));
    f.panels.push_back(w);
    figure(f, fmt::format("Frequency responses; the dashed line marks the cadence frequency {:.2f} rad/s, where S_d makes "
                          "|W| = 0 and |S| = 1.", sum.with_sd->omega_d_rad_s));
    std::vector<std::vector<std::string>> rows;
    for (const CadenceController* c : {&*sum.with_sd, sum.without_sd ? &*sum.without_sd : nullptr}) {
      if (c == nullptr) continue;
      rows.push_back({c->with_sd ? "with_sd" : "without_sd", num(c->margins.gain), num(c->margins.phase_deg),
                      num(c->margins.max_sensitivity), num(c->S_at_omega_d), num(c->W_at_omega_d),
                      num(c->reference_rise_time_s), c->accepted ? "accepted" : "refused: " + c->refusal});
    }
    html.table({"controller", "gain margin", "phase margin [deg]", "max |S|", "|S(ω_d)|", "|W(ω_d)| [us/rpm]",
                "designed rise time [s]", ""},
               rows);
    const design::Design& c = sum.with_sd->design;
    html.preformatted(
        fmt::format("R   = {}\nS   = {}\nT   = {}\nA_aw = {}\nS_d = {}\nR_d = {}",
                    poly_text(c.rst.R.coefficient_vector()), poly_text(c.rst.S.coefficient_vector()),
                    poly_text(c.rst.T.coefficient_vector()), poly_text(c.rst.A_aw.coefficient_vector()),
                    poly_text(c.Sd.coefficient_vector()), poly_text(c.Rd.coefficient_vector())));
  }

  // --- trials
  const auto tracking_section = [&](const char* key, const std::optional<TrialRecord>& r,
                                    const std::optional<TrackingEvaluation>& e, const std::string& title) {
    if (!r || !e) return;
    html.heading(title, 3);
    figure(test_figure(std::string("test_") + key, *r, true, false), title);
    std::vector<std::pair<std::string, std::string>> kv = {{"end", end_text(e->outcome)}};
    kv.push_back({"rise time (mean of steps, 10-90 %)", num(e->rise_time_s) + " s (t_rF = " + num(cfg.design.t_rF_s) + " s)"});
    add_error_rows(kv, *e);
    html.key_values(kv);
  };
  const auto rejection_section = [&](const char* key, const std::optional<TrialRecord>& r,
                                     const std::optional<RejectionEvaluation>& e, const std::string& title) {
    if (!r || !e) return;
    html.heading(title, 3);
    figure(test_figure(std::string("test_") + key, *r, true, true), title);
    std::vector<std::pair<std::string, std::string>> kv = {{"end", end_text(e->outcome)}};
    kv.push_back({"max deviation (ripple averaged)", num(e->max_deviation_rpm) + " rpm"});
    add_error_rows(kv, *e);
    html.key_values(kv);
  };
  html.heading("3. Closed-loop tests with S_d");
  tracking_section("ct", trials.ct, sum.ct, "Test CT: reference steps (Bild 10)");
  rejection_section("dr", trials.dr, sum.dr, "Test DR: resistance steps (Bild 11)");
  if (trials.ct_without_sd || trials.dr_without_sd) {
    html.heading("4. The same tests without S_d");
    tracking_section("ct_without_sd", trials.ct_without_sd, sum.ct_without_sd, "Test CT without S_d");
    rejection_section("dr_without_sd", trials.dr_without_sd, sum.dr_without_sd, "Test DR without S_d");
  }
  if (sum.ripple_evaluated) {
    html.heading("5. Ripple at the cadence frequency");
    std::vector<std::vector<std::string>> rows;
    if (sum.ripple_with_sd) rows.push_back({"with_sd", num(sum.ripple_with_sd->cadence_rpm), num(sum.ripple_with_sd->pulse_width_us)});
    if (sum.ripple_without_sd) {
      rows.push_back({"without_sd", num(sum.ripple_without_sd->cadence_rpm), num(sum.ripple_without_sd->pulse_width_us)});
    }
    html.table({"controller", "cadence ripple [rpm]", "pulse-width ripple [us]"}, rows);
    html.paragraph("First crank-angle harmonic amplitude, fitted over the nominal-resistance window of Test DR. "
                   "With S_d the ripple stays in the cadence but hardly reaches the pulse width (seed 000 §4.2).");
    if (trials.dr && trials.dr_without_sd && sum.ripple_with_sd) {
      Figure f;
      f.name = "ripple_comparison";
      f.height_px = 280;
      const double t0 = sum.ripple_with_sd->window_s.first;
      const double t1 = std::min(t0 + 8.0, sum.ripple_with_sd->window_s.second);
      Panel c, w;
      c.title = "cadence in Test DR (zoom)";
      c.ylabel = "cadence [rpm]";
      c.x_range = std::make_pair(t0, t1);
      c.series.push_back(series("with S_d", body(trials.dr->t_s), body(trials.dr->cadence_rpm), kBlue));
      c.series.push_back(series("without S_d", body(trials.dr_without_sd->t_s), body(trials.dr_without_sd->cadence_rpm), kGrey, "lines", true));
      w.title = "pulse width in Test DR (zoom)";
      w.ylabel = "pulse width [us]";
      w.xlabel = "time [s]";
      w.x_range = c.x_range;
      w.series.push_back(series("with S_d", body(trials.dr->t_s), body(trials.dr->pulse_width_us), kGreen));
      w.series.push_back(series("without S_d", body(trials.dr_without_sd->t_s), body(trials.dr_without_sd->pulse_width_us), kGrey, "lines", true));
      f.panels = {c, w};
      figure(f, "The intra-cycle ripple with and without S_d.");
    }
  }
  html.heading("6. Stops, timing, files");
  std::vector<std::vector<std::string>> rows;
  for (const auto& [trial, t] : sum.timing) {
    std::string reason = "-";
    for (const auto& [name, r] : stop_reasons) {
      if (name == trial) reason = r;
    }
    rows.push_back({trial, reason, num(static_cast<double>(t.ticks), "{:.0f}"), num(t.tick_compute_mean_us),
                    num(t.tick_compute_max_us), num(t.wall_time_s)});
  }
  html.table({"test", "stop reason", "ticks", "tick work mean [us]", "tick work max [us]", "wall time [s]"}, rows);
  html.paragraph("Every signal of every test is in logs/<test>.csv (journalled while the test ran) and logs/<test>.mat; "
                 "the numbers above are in summary.json, the terminal output in session.log.");
  if (!figures_failed.empty()) html.warning("Some figures could not be drawn:\n" + figures_failed);
  std::string path = out_dir + "/report.html";
  html.write(path);
  return path;
}

}  // namespace fesctl::sessions
