// Figures and report.html of the ergometer calibration: Fig. 5.7 (the weight's load moment
// over the crank angle: the set-up), Figs. 5.8-5.9 (calibrated motor moment against the
// moment the fitted model says the motor gave; 5.8 with (5.8)'s constant-speed assumption,
// 5.9 with (5.7)'s J_c dw/dt kept, where the thesis shows its customised controller),
// Fig. 5.10 (lower-limit staircase) and the upper-limit staircase.
#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/report/plot.hpp"
#include "fesctl/sessions/ergometer_calibration/ergometer_calibration_session.hpp"

namespace fesctl::sessions {

namespace {

using report::Figure;
using report::Panel;
using report::Series;

Series line(std::string title, std::vector<double> x, std::vector<double> y, const char* color,
            bool dashed = false) {
  Series s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.dashed = dashed;
  s.line_width = 1.2;
  return s;
}

Figure moment_figure(const std::string& name, const std::string& title,
                     const simulation::MotorMomentTrace& tr, double serial_period_s) {
  std::vector<double> x, difference;
  for (std::size_t i = 0; i < tr.t_s.size(); ++i) {
    x.push_back(static_cast<double>(i) * serial_period_s);
    difference.push_back(tr.measured_Nm[i] - tr.reference_Nm[i]);
  }
  Panel upper;
  upper.title = title;
  upper.ylabel = "moment [N m]";
  upper.series.push_back(line("m_M^C* (calibrated)", x, tr.measured_Nm, "#1f5fa8"));
  upper.series.push_back(line("model reference", x, tr.reference_Nm, "#c0392b", true));
  Panel lower;
  lower.title = "difference";
  lower.xlabel = "record time, the speed runs one after the other [s]";
  lower.ylabel = "[N m]";
  lower.series.push_back(line("m_M^C* - reference", x, difference, "#555555"));
  return Figure{name, {upper, lower}, 900, 560};
}

Figure staircase_figure(const std::string& name, const std::string& what,
                        const simulation::LimitStaircaseTrace& tr, double a, double b) {
  std::vector<double> limit;
  for (const double level : tr.level) limit.push_back(a * level + b);
  Panel upper;
  upper.title = what + " moment-limit calibration";
  upper.ylabel = "moment [N m]";
  upper.series.push_back(line("m_M^C* - M^_s", tr.t_s, tr.moment_minus_compensation_Nm, "#7fa7d6"));
  upper.series.push_back(line("calibrated limit", tr.t_s, limit, "#c0392b", true));
  Panel lower;
  lower.title = "setting";
  lower.xlabel = "time [s]";
  lower.ylabel = what == "lower" ? "lb_m" : "ub_m";
  Series s = line("setting", tr.t_s, tr.level, "#2e8b57");
  s.style = "steps";
  lower.series.push_back(s);
  return Figure{name, {upper, lower}, 900, 520};
}

std::string pm(double v, double s) { return fmt::format("{:.4f} +- {:.4f}", v, s); }

}  // namespace

std::vector<std::string> write_ergometer_calibration_report(const simulation::ErgometerCalibrationResult& r,
                                                            const ErgometerCalibrationConfig& config,
                                                            const std::string& out_dir, bool plots) {
  const plants::ErgometerParameters device;
  std::vector<Figure> figures;
  {
    std::vector<double> phi, load;
    for (int d = 0; d <= 360; d += 2) {
      phi.push_back(d);
      load.push_back(-config.weight_kg * 9.81 * device.crank_arm_length_m *
                     std::cos(d * std::numbers::pi / 180.0));
    }
    Panel p;
    p.title = fmt::format("Moment calibration: {} kg at {} m, m_L = -m g l_c cos(phi) (5.9)",
                          config.weight_kg, device.crank_arm_length_m);
    p.xlabel = "crank angle phi [deg]";
    p.ylabel = "m_L [N m]";
    p.series.push_back(line("m_L", phi, load, "#1f5fa8"));
    figures.push_back(Figure{"fig5_7_load_moment", {p}, 900, 360});
  }
  figures.push_back(moment_figure("fig5_8_motor_moment_constant_speed",
                                  "Built-in controller, (5.8): dw/dt = 0 assumed",
                                  r.motor_moment_constant_speed_trace, device.serial_period_s));
  figures.push_back(moment_figure("fig5_9_motor_moment_with_inertia",
                                  "Built-in controller, (5.7) with J_c dw/dt", r.motor_moment_trace,
                                  device.serial_period_s));
  const simulation::MomentLimitCalibration& l = r.moment_limits;
  figures.push_back(
      staircase_figure("fig5_10_lower_limit", "lower", r.lower_limit_trace, l.k_lower_a, l.k_lower_b));
  figures.push_back(staircase_figure("upper_limit", "upper", r.upper_limit_trace, l.k_upper_a, 0.0));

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

  report::HtmlReport html("Ergometer calibration (thesis 5.4.1) on the virtual motorised ergometer");
  const simulation::MotorMomentCalibration& m = r.motor_moment;
  const simulation::MotorMomentCalibration& c = r.motor_moment_constant_speed;
  const plants::ErgometerTruth& t = r.truth;
  html.heading("Motor moment (5.6)-(5.9)");
  html.table(
      {"constant", "(5.7) with J_c dw/dt", "(5.8) constant speed", "truth"},
      {{"k_ma [N m]", pm(m.k_ma, m.k_ma_std), pm(c.k_ma, c.k_ma_std), fmt::format("{}", t.k_ma_Nm)},
       {"k_mb [N m]", pm(m.k_mb, m.k_mb_std), pm(c.k_mb, c.k_mb_std), fmt::format("{}", t.k_mb_Nm)},
       {"M_s [N m]", pm(m.M_s, m.M_s_std), pm(c.M_s, c.M_s_std), fmt::format("{}", t.static_friction_Nm)},
       {"k_f [N m s]", pm(m.k_f, m.k_f_std), pm(c.k_f, c.k_f_std), fmt::format("{}", t.damping_Nms)},
       {"J_c [kg m^2]", pm(m.inertia_kgm2, m.inertia_std_kgm2), "-",
        fmt::format("{}", device.crank_inertia_kgm2)},
       {"residual std [N m]", fmt::format("{:.3f}", m.residual_std_Nm),
        fmt::format("{:.3f}", c.residual_std_Nm), "-"}});
  html.paragraph(
      fmt::format("{} serial samples; the crank's angle, speed and acceleration from revolution harmonics "
                  "of the absolute angle, {:.0f} ms before each moment count.",
                  m.samples, m.moment_delay_s * 1e3));
  html.heading(
      "Moment limits (5.12)-(5.15), static compensation (5.10)-(5.11), cadence reference (5.16)-(5.17)");
  html.key_values(
      {{"k_lower_a [N m]", pm(l.k_lower_a, l.k_lower_a_std) + fmt::format(" (true {})", t.k_lower_a_Nm)},
       {"k_lower_b [N m]", pm(l.k_lower_b, l.k_lower_b_std) + fmt::format(" (true {})", t.k_lower_b_Nm)},
       {"k_upper_a [N m]", pm(l.k_upper_a, l.k_upper_a_std) + fmt::format(" (true {})", t.k_upper_a_Nm)},
       {"scm", fmt::format("{} ({:.3f} N m)", r.static_compensation.scm, r.static_compensation.moment_Nm)},
       {"cad_r for 40 rpm",
        fmt::format("{} (k_omega {:.4f}; reached {:.2f} rpm)", r.cadence_reference.cad_r,
                    r.cadence_reference.k_omega, r.cadence_reference.achieved_cadence_rpm)}});
  for (const std::string& p : paths) html.figure(p, std::filesystem::path(p).stem().string());
  if (!failed.empty()) html.warning("Some figures could not be drawn:\n" + failed);
  html.paragraph("Every run is journalled in logs/<stage>.csv; the numbers are in summary.json.");
  html.write(out_dir + "/report.html");
  return paths;
}

}  // namespace fesctl::sessions
