// Figures 5.24-5.26 of the thesis from the session's results, and report.html.
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "fesctl/design/closed_loop.hpp"
#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/report/plot.hpp"
#include "fesctl/sessions/common/session_report.hpp"
#include "fesctl/sessions/motor_cadence/motor_cadence_session.hpp"

namespace fesctl::sessions {

namespace {

report::Series series(std::string title, std::vector<double> x, std::vector<double> y, bool dashed = false) {
  report::Series s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.dashed = dashed;
  return s;
}

report::Panel panel(std::string title, std::string ylabel, std::vector<report::Series> s,
                    std::string xlabel = "t [s]") {
  report::Panel p;
  p.title = std::move(title);
  p.xlabel = std::move(xlabel);
  p.ylabel = std::move(ylabel);
  p.series = std::move(s);
  return p;
}

report::Figure identification_figure(const MotorModel& m) {  // Fig. 5.24
  report::Figure f;
  f.name = "fig_5_24_identification";
  f.height_px = 600;
  f.panels.push_back(panel("Test PRBS: duty cycle", "duty cycle [%]", {series("gamma", m.t_s, m.u_percent)}));
  f.panels.push_back(
      panel("cadence: measured (EKF) and simulated model", "cadence [rpm]",
            {series("measured", m.t_s, m.y_rpm), series("model", m.t_s, m.y_simulated_rpm, true)}));
  return f;
}

report::Figure frequency_figure(const MotorDesignResult& d) {  // Fig. 5.25
  const design::ClosedLoop with(d.design.plant, d.design.rst), without(d.design.plant, d.design.feedback_rst);
  const double w_max = M_PI / d.design.plant.Ts_s();
  std::vector<double> w, s_rc, t_rc, s_fb, t_fb, hr;
  const auto dB = [](std::complex<double> z) { return 20.0 * std::log10(std::max(std::abs(z), 1e-12)); };
  for (int i = 0; i < 1500; ++i) {
    const double x = std::pow(10.0, -1.0 + (std::log10(w_max * 0.9999) + 1.0) * i / 1499.0);
    const design::FrequencyPoint a = with.at(x), b = without.at(x);
    w.push_back(x);
    s_rc.push_back(dB(a.S));
    t_rc.push_back(dB(a.T));
    s_fb.push_back(dB(b.S));
    t_fb.push_back(dB(b.T));
    hr.push_back(dB(b.Tr));
  }
  report::Figure f;
  f.name = "fig_5_25_frequency_responses";
  report::Panel p = panel("S, T and H_r with (thin) and without (bold) the plug-in", "magnitude [dB]",
                          {series("S with plug-in", w, s_rc), series("T with plug-in", w, t_rc, true),
                           series("S feedback only", w, s_fb), series("T feedback only", w, t_fb, true),
                           series("H_r", w, hr, true)},
                          "w [rad/s]");
  p.series[2].line_width = 3.0;
  p.series[3].line_width = 3.0;
  p.log_x = true;
  p.x_markers = {4.18, 8.36};
  f.panels.push_back(std::move(p));
  return f;
}

report::Figure test_c_figure(const MotorTestCResult& c, double switch_on_s) {  // Fig. 5.26
  const ErgometerTrace& t = c.customised;
  report::Figure f;
  f.name = "fig_5_26_test_c";
  f.height_px = 900;
  std::vector<report::Series> cadence = {series("cadence (EKF)", t.t_s, t.cadence_rpm),
                                         series("reference", t.t_s, t.reference_rpm, true)};
  if (c.builtin.size() > 0)
    cadence.push_back(series("built-in controller", c.builtin.t_s, c.builtin.cadence_rpm));
  report::Panel p0 = panel("cadence; plug-in switched on at the marker", "cadence [rpm]", std::move(cadence));
  p0.x_markers = {switch_on_s};
  f.panels.push_back(std::move(p0));
  f.panels.push_back(panel("control signal", "duty cycle [%]", {series("u", t.t_s, t.duty_percent)}));
  f.panels.push_back(
      panel("active drive torque (rider)", "torque [N m]", {series("m_A", t.t_s, t.active_torque_Nm)}));
  f.panels.push_back(panel("pulse width", "pulse width [us]", {series("pw", t.t_s, t.pulse_width_us)}));
  return f;
}

}  // namespace

std::string write_motor_cadence_report(const MotorCadenceResult& r, const std::string& out_dir, bool plots) {
  report::HtmlReport html("fesctl motor-cadence");
  html.heading("Identified model (Test PRBS)");
  const MotorModel& m = r.model;
  html.key_values(
      {{"B", fmt::format("{}", fmt::join(m.B, ", "))},
       {"A", fmt::format("{}", fmt::join(m.A, ", "))},
       {"nk", std::to_string(m.nk)},
       {"DC gain [rpm/%]", fmt::format("{:.3f} ((5.34): 0.593; the thesis prints 1.16)", m.dc_gain)}});
  std::vector<report::Figure> figures{identification_figure(m)};
  if (r.design) figures.push_back(frequency_figure(*r.design));
  if (r.test_c) {
    const MotorTestCResult& c = *r.test_c;
    html.heading("Test C");
    html.key_values(
        {{"cadence variation, built-in [rpm]", fmt::format("{:.2f}", c.cadence_variation_rpm.builtin)},
         {"cadence variation, feedback only [rpm]",
          fmt::format("{:.2f}", c.cadence_variation_rpm.feedback_only)},
         {"cadence variation, with plug-in [rpm]",
          fmt::format("{:.2f}", c.cadence_variation_rpm.with_repetitive)},
         {"amplitude of the variation (half peak to peak), built-in / feedback only / with plug-in [rpm]",
          fmt::format("{:.2f} / {:.2f} / {:.2f}", c.cadence_amplitude_rpm.builtin,
                      c.cadence_amplitude_rpm.feedback_only, c.cadence_amplitude_rpm.with_repetitive)}});
    figures.push_back(test_c_figure(c, c.switch_on_s));
  }
  return finish_report(html, figures, out_dir, plots);
}

}  // namespace fesctl::sessions
