// Files of the knee session: summary.json (the typed results serialised once), the figures
// of seed 003 (Fig. 3 identification, Fig. 4 tracking, Fig. 5 disturbances, Figs. 6-7 at low
// extension, plus the static ramp) and report.html.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "fesctl/design/design_json.hpp"
#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/report/plot.hpp"
#include "fesctl/sessions/knee/knee_session.hpp"

namespace fesctl::sessions {

namespace {

nlohmann::json complex_list(const std::vector<std::complex<double>>& z) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : z) j.push_back({p.real(), p.imag()});
  return j;
}

// The design module's serialisation: an infinite margin (no crossing) is written as null.
nlohmann::json margins_json(const design::Margins& m) { return design::to_json(m); }

std::vector<double> times(std::size_t n, double Ts_s) {
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k) * Ts_s;
  return t;
}

report::Series series(std::string title, std::vector<double> x, std::vector<double> y, const char* color,
                      std::string style = "lines", bool dashed = false) {
  report::Series s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.style = std::move(style);
  s.dashed = dashed;
  s.line_width = 1.4;
  return s;
}

constexpr const char* kBlue = "#1f5fa8";
constexpr const char* kRed = "#c0392b";
constexpr const char* kGreen = "#2e8b57";
constexpr const char* kGrey = "#555555";

/// Angle above pulse width (and the external moment when given), as the paper's figures.
report::Figure loop_figure(const std::string& name, const std::string& title,
                           const simulation::KneeLoopRecord& r, const std::vector<double>* desired,
                           bool with_moment) {
  const std::vector<double> t = times(r.angle.size(), r.Ts_s);
  report::Panel angle;
  angle.title = title;
  angle.ylabel = "knee angle Theta";
  if (!with_moment) angle.y_range = std::make_pair(0.0, 1.05);  // a fallen shank goes below 0
  angle.series.push_back(series("r", t, r.reference, kRed, "steps", true));
  if (desired) angle.series.push_back(series("y_m", t, *desired, kGrey, "lines", true));
  angle.series.push_back(series("y", t, r.angle, kBlue));
  report::Panel pw;
  pw.ylabel = "pulse width u [us]";
  pw.xlabel = with_moment ? "" : "time [s]";
  pw.series.push_back(series("u", t, r.pulse_width_us, kGreen, "steps"));
  report::Figure f{name, {angle, pw}, 900, 300};
  if (with_moment) {
    report::Panel m;
    m.ylabel = "external moment [N m]";
    m.xlabel = "time [s]";
    m.series.push_back(series("M_ext (< 0 push, > 0 lift)", t, r.external_moment_Nm, kGrey, "steps"));
    f.panels.push_back(m);
  }
  return f;
}

std::vector<report::Figure> figures(const KneeSessionResult& r) {
  std::vector<report::Figure> out;
  report::Panel ramp;
  ramp.title = fmt::format(
      "Static ramp at {} mA and the knee's static curve; operating point {:.3g} us at Theta {:.2g}",
      r.ramp.current_mA, r.ramp.operating_pulse_width_us, r.ramp.operating_angle);
  ramp.xlabel = "pulse width [us]";
  ramp.ylabel = "knee angle Theta";
  ramp.series.push_back(series("ramp (measured)", r.ramp.pulse_width_us, r.ramp.angle, kBlue));
  ramp.series.push_back(
      series("static curve", r.ramp.static_pulse_width_us, r.ramp.static_angle, kRed, "lines", true));
  out.push_back({"ramp", {ramp}, 900, 420});

  report::Panel u;
  u.title = "Fig. 3: PRBS (estimation, then validation part)";
  u.ylabel = "pulse width [us]";
  u.series.push_back(series("u", r.model.t_s, r.model.pulse_width_us, kGreen, "steps"));
  report::Panel y;
  y.ylabel = "knee angle Theta";
  y.xlabel = "time [s]";
  y.series.push_back(series("measured", r.model.t_s, r.model.angle, kBlue));
  y.series.push_back(
      series(fmt::format("ARX 2/0/2 simulated (validation fit {:.1f} %)", r.model.fit_validation_percent),
             r.model.t_s, r.model.angle_simulated, kRed, "lines", true));
  y.x_markers.push_back(static_cast<double>(r.model.estimation_samples) *
                        (r.model.t_s.size() > 1 ? r.model.t_s[1] : 0.1));
  out.push_back({"identification", {u, y}, 900, 300});

  out.push_back(
      loop_figure("fig4_tracking_c1", "Fig. 4: C1, tracking", r.tracking.run, &r.tracking.desired, false));
  out.push_back(loop_figure("fig5_disturbance_c1", "Fig. 5: C1, pushes and lifts of the shank, saturation",
                            r.disturbance.run, nullptr, true));
  out.push_back(loop_figure("fig6_low_extension_c2",
                            fmt::format("Fig. 6: C2 at Theta = {:g} ({})", r.low_extension_angle,
                                        r.low_c2.stable ? "stable" : "not stable"),
                            r.low_c2.run, nullptr, false));
  out.push_back(loop_figure(
      "fig7_low_extension_c3",
      fmt::format("Fig. 7: C3 (k_p = {:g}) at Theta = {:g} ({})", r.designs[2].settings.gain_scale,
                  r.low_extension_angle, r.low_c3.stable ? "stable" : "not stable"),
      r.low_c3.run, nullptr, false));
  return out;
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "inf"; }

std::string poly_text(const std::vector<double>& c) {
  std::string s;
  for (std::size_t i = 0; i < c.size(); ++i)
    s += i == 0 ? fmt::format("{:.6g}", c[i])
                : fmt::format(" {} {:.6g} q^-{}", c[i] < 0 ? "-" : "+", std::abs(c[i]), i);
  return s;
}

std::string poles_text(const std::vector<std::complex<double>>& z) {
  std::string s;
  for (const auto& p : z) s += fmt::format("{}{:.4f}{:+.4f}j", s.empty() ? "" : ", ", p.real(), p.imag());
  return s;
}

void write_report(const KneeSessionResult& r, const std::vector<std::string>& svgs, const std::string& path) {
  report::HtmlReport h("fesctl session knee: knee-angle control (IFAC 2000, seed 003)");
  h.paragraph(r.header.command);
  h.heading("1. Static ramp and operating point");
  h.key_values({{"current", fmt::format("{} mA", r.ramp.current_mA)},
                {"operating point", fmt::format("Theta^s = {:g}, u^s = {:.1f} us", r.ramp.operating_angle,
                                                r.ramp.operating_pulse_width_us)},
                {"static angle at 500 us", num(r.ramp.angle_at_max_pulse_width)}});
  h.heading("2. Identification (ARX na = 2, nb = 0, nk = 2)");
  h.preformatted(fmt::format(
      "A = {}\nB = {} (nk = {})\npoles {}\nDC gain {:.6g} per us\n"
      "fit: estimation {:.1f} %, validation {:.1f} %\n"
      "model (14): A = 1 - 1.21 q^-1 + 0.41 q^-2, B = 0.0005534, poles 0.605 +- 0.2097j, gain 0.002767\n"
      "plant linearised at Theta {:g}: poles {}, DC gain {:.6g}",
      poly_text(r.model.A), poly_text(r.model.B), r.model.nk, poles_text(r.model.poles), r.model.dc_gain,
      r.model.fit_estimation_percent, r.model.fit_validation_percent, r.linearisation.angle,
      poles_text(r.linearisation.poles), r.linearisation.dc_gain));
  std::vector<std::vector<std::string>> rows;
  for (const KneeOrderCandidate& o : r.model.order_comparison)
    rows.push_back({std::to_string(o.na), std::to_string(o.nb), std::to_string(o.nk),
                    fmt::format("{:.1f}", o.fit_validation_percent),
                    fmt::format("{:.3g}", o.loss_estimation)});
  h.table({"na", "nb", "nk", "validation fit [%]", "estimation loss"}, rows);
  h.heading("3. Designs (Table 1) on the identified model and on model (14)");
  rows.clear();
  for (const KneeControllerDesign& d : r.designs)
    rows.push_back({d.name, num(d.settings.closed_loop_rise_time_s), num(d.settings.reference_rise_time_s),
                    num(d.settings.gain_scale), num(d.settings.u_max_us), num(d.margins.gain),
                    num(d.margins.phase_deg), num(d.margins_model14.gain), num(d.margins_model14.phase_deg)});
  h.table({"", "t_r A_o [s]", "t_r A_m [s]", "k_p", "u_max [us]", "g_m", "phi_m [deg]", "g_m (14)",
           "phi_m (14) [deg]"},
          rows);
  h.heading("4. Closed-loop tests on the virtual knee");
  rows.clear();
  for (const KneeHold& k : r.tracking.holds)
    rows.push_back({num(k.angle), num(k.rms_error), num(k.peak_to_peak)});
  h.table({"C1 hold at Theta", "RMS of r - y (end of hold)", "peak-to-peak"}, rows);
  h.key_values({{"C1 tracking: RMS of y_m - y", num(r.tracking.rms_error)},
                {"C1 disturbances: largest |r - y|", num(r.disturbance.largest_deviation)},
                {"C1 disturbances: saturated samples", std::to_string(r.disturbance.saturated_samples)},
                {"C1 disturbances: final |r - y|", num(r.disturbance.final_error)},
                {fmt::format("C2 at Theta {:g}", r.low_extension_angle),
                 fmt::format("{}, peak-to-peak {}", r.low_c2.stable ? "stable" : "not stable",
                             num(r.low_c2.peak_to_peak))},
                {fmt::format("C3 at Theta {:g}", r.low_extension_angle),
                 fmt::format("{}, peak-to-peak {}, RMS error {}", r.low_c3.stable ? "stable" : "not stable",
                             num(r.low_c3.peak_to_peak), num(r.low_c3.rms_error))}});
  if (r.low_c2.stable) h.warning("C2 stayed stable at low extension (the paper: unstable)");
  if (!r.low_c3.stable) h.warning("C3 did not stabilise at low extension (the paper: stable)");
  for (const std::string& f : svgs) h.figure(f, std::filesystem::path(f).stem().string());
  h.write(path);
}

}  // namespace

nlohmann::json KneeRampResult::to_json() const {
  return {{"current_mA", current_mA},
          {"operating_point", {{"angle", operating_angle}, {"pulse_width_us", operating_pulse_width_us}}},
          {"static_angle_at_max_pulse_width", angle_at_max_pulse_width},
          {"static_curve", {{"pulse_width_us", static_pulse_width_us}, {"angle", static_angle}}}};
}

nlohmann::json KneeOrderCandidate::to_json() const {
  return {{"na", na},
          {"nb", nb},
          {"nk", nk},
          {"fit_validation_percent", fit_validation_percent},
          {"loss_estimation", loss_estimation}};
}

nlohmann::json KneeIdentifiedModel::to_json() const {
  nlohmann::json orders = nlohmann::json::array();
  for (const KneeOrderCandidate& o : order_comparison) orders.push_back(o.to_json());
  return {{"A", A},
          {"B", B},
          {"nk", nk},
          {"poles", complex_list(poles)},
          {"dc_gain", dc_gain},
          {"fit_estimation_percent", fit_estimation_percent},
          {"fit_validation_percent", fit_validation_percent},
          {"estimation_samples", estimation_samples},
          {"validation_samples", validation_samples},
          {"order_comparison", orders}};
}

nlohmann::json KneeLinearisationSummary::to_json() const {
  return {{"angle", angle},
          {"pulse_width_us", pulse_width_us},
          {"poles", complex_list(poles)},
          {"dc_gain", dc_gain},
          {"damping_ratio", damping_ratio},
          {"natural_frequency_rad_s", natural_frequency_rad_s}};
}

nlohmann::json KneeControllerDesign::to_json() const {
  return {{"closed_loop_rise_time_s", settings.closed_loop_rise_time_s},
          {"reference_rise_time_s", settings.reference_rise_time_s},
          {"gain_scale", settings.gain_scale},
          {"u_max_us", settings.u_max_us},
          {"margins", margins_json(margins)},
          {"stable", stable},
          {"margins_model14", margins_json(margins_model14)},
          {"stable_model14", stable_model14}};
}

nlohmann::json KneeHold::to_json() const {
  return {{"angle", angle}, {"rms_error", rms_error}, {"peak_to_peak", peak_to_peak}};
}

nlohmann::json KneeTrackingResult::to_json() const {
  nlohmann::json h = nlohmann::json::array();
  for (const KneeHold& k : holds) h.push_back(k.to_json());
  return {{"rms_error", rms_error},
          {"max_abs_error", max_abs_error},
          {"saturated_samples", run.saturated_samples},
          {"holds", h}};
}

nlohmann::json KneeDisturbanceResult::to_json() const {
  return {{"largest_deviation", largest_deviation},
          {"saturated_samples", saturated_samples},
          {"final_error", final_error}};
}

nlohmann::json KneeLowExtensionRun::to_json() const {
  return {{"stable", stable},
          {"oscillation_amplitude", peak_to_peak / 2.0},
          {"peak_to_peak", peak_to_peak},
          {"growth", growth},
          {"rms_error", rms_error},
          {"saturated_samples", saturated_samples}};
}

nlohmann::json KneeSessionResult::to_json(const KneeSessionConfig& config) const {
  nlohmann::json j;
  header.add_to(j);
  j["config"] = knee_config_to_json(config);
  j["ramp"] = ramp.to_json();
  j["model"] = model.to_json();
  j[fmt::format("linearisation_at_{:g}", linearisation.angle)] = linearisation.to_json();
  j["model_14"] = {{"A", {1.0, -1.21, 0.41}}, {"B", {0.0005534}}, {"nk", 2}, {"source", "IFAC 2000 (14)"}};
  nlohmann::json d;
  for (const KneeControllerDesign& c : designs) d[c.name] = c.to_json();
  j["designs"] = d;
  j["tracking"] = tracking.to_json();
  j["disturbance"] = disturbance.to_json();
  j["low_extension"] = {{"angle", low_extension_angle}, {"C2", low_c2.to_json()}, {"C3", low_c3.to_json()}};
  j["journals"] = journals;
  j["figures"] = figures;
  j["report"] = report_path;
  return j;
}

nlohmann::json write_knee_outputs(KneeSessionResult& result, const KneeSessionConfig& config,
                                  const std::string& out_dir, bool plots) {
  namespace fs = std::filesystem;
  fs::create_directories(fs::path(out_dir) / "plots");
  std::vector<std::string> svgs;
  if (plots && report::gnuplot_available()) {
    for (const report::Figure& f : figures(result)) {
      for (const char* format : {"svg", "png"}) {
        const std::string path = (fs::path(out_dir) / "plots" / (f.name + "." + format)).string();
        report::render_figure(f, path, format);
        result.figures.push_back(path);
        if (std::string(format) == "svg") svgs.push_back(path);
      }
    }
  }
  result.report_path = (fs::path(out_dir) / "report.html").string();
  write_report(result, svgs, result.report_path);
  nlohmann::json document = result.to_json(config);
  write_summary(document, (fs::path(out_dir) / "summary.json").string());
  return document;
}

}  // namespace fesctl::sessions
