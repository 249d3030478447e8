// Figures and report.html of the crank estimation: Figs. 5.14/5.16 (Tests A/B: estimated
// cadence k^_omega omega^_T with the uncalibrated measurement omega_T* and the truth, k_omega
// estimated and true, the estimated motor moment), Figs. 5.15/5.17 (angle estimate, truth
// and the sector-border measurements; the estimation error), all with the sector disk
// (configuration 1) as in the thesis, and the active torque of Test P (5.29).
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/report/plot.hpp"
#include "fesctl/sessions/crank_estimation/crank_estimation_session.hpp"

namespace fesctl::sessions {

namespace {

using report::Figure;
using report::Panel;
using report::Series;
using Samples = std::vector<simulation::CrankEstimationSample>;

template <class F>
Series series(const std::string& title, const Samples& s, F value, const char* color,
              std::string style = "lines", bool dashed = false) {
  Series out;
  out.title = title;
  for (const auto& x : s) {
    const double v = value(x);
    if (!std::isfinite(v)) continue;
    out.x.push_back(x.t_s);
    out.y.push_back(v);
  }
  out.color = color;
  out.style = std::move(style);
  out.dashed = dashed;
  out.line_width = 1.2;
  return out;
}

Figure cadence_figure(const std::string& name, const std::string& title, const Samples& s) {
  Panel cad;
  cad.title = title;
  cad.ylabel = "cadence [rpm]";
  cad.series.push_back(series(
      "omega^ = k^_omega omega^_T", s, [](const auto& x) { return x.cadence_rpm; }, "#1f5fa8"));
  cad.series.push_back(series(
      "omega_T* (uncalibrated)", s, [](const auto& x) { return x.cadence_T_measured_rpm; }, "#7f7f7f",
      "lines", true));
  cad.series.push_back(series(
      "true", s, [](const auto& x) { return x.cadence_true_rpm; }, "#c0392b", "lines", true));
  Panel k;
  k.title = "cadence calibration factor";
  k.ylabel = "k_omega";
  k.series.push_back(series(
      "k^_omega", s, [](const auto& x) { return x.k_omega; }, "#1f5fa8"));
  k.series.push_back(series(
      "true omega / omega_T", s, [](const auto& x) { return x.k_omega_true; }, "#c0392b", "lines", true));
  Panel m;
  m.title = "motor moment";
  m.xlabel = "time [s]";
  m.ylabel = "m_M [N m]";
  m.series.push_back(series(
      "m^_M (EKF)", s, [](const auto& x) { return x.motor_moment_Nm; }, "#2e8b57"));
  return Figure{name, {cad, k, m}, 900, 720};
}

Figure angle_figure(const std::string& name, const std::string& title, const Samples& s) {
  Panel a;
  a.title = title;
  a.ylabel = "angle [deg]";
  a.y_range = std::make_pair(0.0, 360.0);
  a.series.push_back(series(
      "phi^ (EKF)", s, [](const auto& x) { return x.angle_deg; }, "#1f5fa8", "points"));
  a.series.push_back(series(
      "true", s, [](const auto& x) { return x.angle_true_deg; }, "#c0392b", "points"));
  a.series.push_back(series(
      "sector borders phi*", s, [](const auto& x) { return x.angle_measured_deg; }, "#000000", "points"));
  Panel e;
  e.title = "angle estimation error";
  e.xlabel = "time [s]";
  e.ylabel = "error [deg]";
  e.y_range = std::make_pair(-10.0, 10.0);
  e.series.push_back(series(
      "phi^ - phi", s, [](const auto& x) { return std::remainder(x.angle_deg - x.angle_true_deg, 360.0); },
      "#1f5fa8"));
  return Figure{name, {a, e}, 900, 560};
}

std::string num(double v, const char* spec = "{:.3f}") { return fmt::format(fmt::runtime(spec), v); }

}  // namespace

std::vector<std::string> write_crank_estimation_report(const simulation::CrankEstimationResult& r,
                                                       const CrankEstimationTraces& traces,
                                                       const std::string& out_dir, bool plots) {
  std::vector<Figure> figures{
      cadence_figure("fig5_14_test_a_cadence", "Test A (isokinetic, sector disk): cadence", traces.test_a),
      angle_figure("fig5_15_test_a_angle", "Test A (isokinetic, sector disk): angle", traces.test_a),
      cadence_figure("fig5_16_test_b_cadence", "Test B (isotonic, sector disk): cadence", traces.test_b),
      angle_figure("fig5_17_test_b_angle", "Test B (isotonic, sector disk): angle", traces.test_b)};
  {
    Panel p;
    p.title = "Test P, stimulated part: active torque m^_A = -m^_M - LUT(phi^) (5.29)";
    p.xlabel = "time [s]";
    p.ylabel = "torque [N m]";
    p.series.push_back(series(
        "m^_A", traces.test_p, [](const auto& x) { return x.active_torque_Nm; }, "#1f5fa8"));
    p.series.push_back(series(
        "rider's true muscle torque", traces.test_p, [](const auto& x) { return x.active_torque_true_Nm; },
        "#c0392b", "lines", true));
    figures.push_back(Figure{"active_torque", {p}, 900, 400});
  }
  std::vector<std::string> paths;
  std::string failed;
  if (plots && report::gnuplot_available()) {
    for (const Figure& f : figures) {
      const std::string path = (std::filesystem::path(out_dir) / (f.name + ".svg")).string();
      try {
        report::render_figure(f, path, "svg");
        paths.push_back(path);
      } catch (const std::exception& e) {
        failed += f.name + ": " + e.what() + "\n";
      }
    }
  }
  report::HtmlReport html("Crank-state estimation (thesis 5.4.3-5.4.4), subject " + r.subject);
  html.heading("Tests A and B");
  std::vector<std::vector<std::string>> rows;
  for (const simulation::CrankEstimationTest& t : r.tests)
    rows.push_back({t.name, t.sensors, t.converged ? num(t.convergence_time_s, "{:.2f}") : "not converged",
                    num(t.angle_error_deg_max_after_convergence, "{:.2f}"),
                    num(t.angle_error_deg_rms_after_convergence, "{:.2f}"),
                    num(t.cadence_error_rpm_rms, "{:.2f}"), num(t.k_omega_final, "{:.4f}"),
                    num(t.k_omega_true, "{:.4f}")});
  html.table({"test", "sensors", "convergence [s]", "max angle error [deg]", "rms angle error [deg]",
              "cadence error rms [rpm]", "k^_omega end", "k_omega true"},
             rows);
  const simulation::ActiveTorqueEstimate& a = r.active_torque;
  html.heading("Active torque (Test P)");
  html.key_values({{"table bins", std::to_string(a.lut_bins)},
                   {"rms error [N m]", num(a.rms_error_Nm, "{:.2f}")},
                   {"rms true torque [N m]", num(a.rms_true_Nm, "{:.2f}")},
                   {"correlation", num(a.correlation, "{:.2f}")},
                   {"per-revolution mean error rms [N m]",
                    num(a.cycle_mean_error_Nm_rms, "{:.2f}") + fmt::format(" ({} revolutions)", a.cycles)}});
  for (const std::string& p : paths) html.figure(p, std::filesystem::path(p).stem().string());
  if (!failed.empty()) html.warning("Some figures could not be drawn:\n" + failed);
  html.paragraph(
      "Every test is journalled in logs/<test>_<sensors>.csv and logs/P.csv; the numbers are in "
      "summary.json.");
  html.write(out_dir + "/report.html");
  return paths;
}

}  // namespace fesctl::sessions
