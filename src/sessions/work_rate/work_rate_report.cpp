// Figures 6.6 (Test T) and 6.7 (Test WRT) of the thesis from the session's results, and
// report.html.
#include <filesystem>

#include <fmt/format.h>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/report/plot.hpp"
#include "fesctl/sessions/common/session_report.hpp"
#include "fesctl/sessions/work_rate/work_rate_session.hpp"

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

report::Figure test_t_figure(const WorkRateTestTResult& t) {  // Fig. 6.6
  report::Figure f;
  f.name = "fig_6_6_test_t";
  f.height_px = 800;
  const RevolutionTrace& r = t.revolutions;
  f.panels.push_back(panel("Test T: pulse width, increased in steps", "pulse width [us]",
                           {series("pw", r.t_s, r.pulse_width_us)}));
  f.panels.push_back(panel("active drive torque, averaged over each revolution", "torque [N m]",
                           {series("estimated (5.29)", r.t_s, r.torque_Nm),
                            series("rider (true)", r.t_s, r.torque_true_Nm, true)}));
  report::Panel p =
      panel("static curve (end of each step)", "torque [N m]",
            {series("end of step", t.step_pulse_width_us, t.step_torque_Nm)}, "pulse width [us]");
  p.x_markers = {t.threshold_us};
  f.panels.push_back(std::move(p));
  return f;
}

report::Figure test_wrt_figure(const WorkRateWrtResult& w) {  // Fig. 6.7
  report::Figure f;
  // figure names are file names without dots: lambda 0.95 -> "lambda_095"
  f.name = fmt::format("fig_6_7_test_wrt_lambda_{:03.0f}", 100.0 * w.forgetting_factor);
  f.height_px = 800;
  const RevolutionTrace& r = w.revolutions;
  f.panels.push_back(panel(
      fmt::format("Test WRT (lambda = {}): work rate, averaged over each revolution", w.forgetting_factor),
      "work rate [W]",
      {series("reference", r.t_s, r.reference_W, true),
       series("reference model H_r", r.t_s, r.reference_model_W), series("measured", r.t_s, r.work_rate_W)}));
  f.panels.push_back(
      panel("stimulation intensity", "pulse width [us]", {series("pw", r.t_s, r.pulse_width_us)}));
  report::Panel g =
      panel("estimated plant gain b^", "b^ [N m/us]", {series("b^", r.t_s, r.gain_estimate_Nm_per_us)});
  if (w.gain_estimate_settled_s) g.x_markers = {*w.gain_estimate_settled_s};
  f.panels.push_back(std::move(g));
  return f;
}

}  // namespace

std::string write_work_rate_report(const WorkRateResult& r, const std::string& out_dir, bool plots) {
  report::HtmlReport html("fesctl work-rate");
  html.heading("Test P and Test T");
  html.key_values(
      {{"passive torque, mean [N m]", fmt::format("{:.3f}", r.test_p.passive_torque_mean_Nm)},
       {"threshold u_thr [us]", r.test_t.found ? fmt::format("{:.0f}", r.test_t.threshold_us) : "none"},
       {"rider's threshold [us]", fmt::format("{:.1f}", r.test_t.threshold_us_true)}});
  std::vector<report::Figure> figures{test_t_figure(r.test_t)};
  for (const WorkRateWrtResult& w : r.test_wrt) {
    html.heading(fmt::format("Test WRT, lambda = {}", w.forgetting_factor));
    html.key_values(
        {{"b^ settled after [s]",
          w.gain_estimate_settled_s ? fmt::format("{:.1f}", *w.gain_estimate_settled_s) : "never"},
         {"tracking rms error [W]", fmt::format("{:.2f}", w.tracking_rms_error_W)},
         {"pulse width [us]", fmt::format("{:.0f} .. {:.0f}", w.pulse_width_min_us, w.pulse_width_max_us)},
         {"smallest work rate [W]", fmt::format("{:.2f}", w.min_work_rate_W)},
         {"0 W plateaus, stimulation off [W]", fmt::format("{:.3f}", w.zero_plateau_work_rate_W)}});
    figures.push_back(test_wrt_figure(w));
  }
  if (r.isotonic) {
    html.heading("Isotonic work rate (§6.2)");
    html.key_values({{"smallest work rate [W]", fmt::format("{:.2f}", r.isotonic->min_work_rate_W)}});
  }
  return finish_report(html, figures, out_dir, plots);
}

}  // namespace fesctl::sessions
