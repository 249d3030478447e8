// Figures of the motor-assisted trike session (the throttle phase, Fig. 4.9; the power phase,
// Fig. 4.11) and report.html.
#include <fmt/format.h>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "fesctl/report/plot.hpp"
#include "fesctl/sessions/common/session_report.hpp"
#include "fesctl/sessions/motor_assisted_trike/motor_assisted_trike_session.hpp"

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

report::Panel panel(std::string title, std::string ylabel, std::vector<report::Series> s) {
  report::Panel p;
  p.title = std::move(title);
  p.xlabel = "t [s]";
  p.ylabel = std::move(ylabel);
  p.series = std::move(s);
  return p;
}

report::Figure phase_figure(const std::string& name, const std::string& what, const TrikeTrace& t,
                            bool reference) {
  report::Figure f;
  f.name = name;
  f.height_px = 1000;
  f.panels.push_back(
      panel(what + ": cadence, held by the motor", "cadence [rpm]",
            {series("reference", t.t_s, t.reference_rpm, true), series("measured", t.t_s, t.cadence_rpm)}));
  std::vector<report::Series> power{series("rider (revolution mean)", t.rev_t_s, t.rev_rider_power_W),
                                    series("motor (revolution mean)", t.rev_t_s, t.rev_motor_power_W)};
  if (reference) power.insert(power.begin(), series("rider reference", t.rev_t_s, t.rev_reference_W, true));
  f.panels.push_back(panel("power", "power [W]", std::move(power)));
  f.panels.push_back(
      panel("stimulation intensity", "pulse width [us]", {series("pw", t.t_s, t.pulse_width_us)}));
  f.panels.push_back(panel("motor torque", "torque [N m]", {series("motor", t.t_s, t.motor_torque_Nm)}));
  return f;
}

}  // namespace

std::string write_motor_assisted_trike_report(const MotorAssistedTrikeResult& r, const std::string& out_dir,
                                              bool plots) {
  report::HtmlReport html("fesctl motor-assisted-trike");
  std::vector<report::Figure> figures;
  if (r.throttle_run) {
    html.heading("Throttle phase (Fig. 4.9)");
    std::vector<std::pair<std::string, std::string>> kv;
    for (const TrikeThrottleSetting& s : r.throttle)
      kv.emplace_back(fmt::format("throttle {:.0f} us", s.pulse_width_us),
                      fmt::format("rider {:.2f} W, motor {:.2f} W, {:.1f} rpm", s.rider_power_W,
                                  s.motor_power_W, s.cadence_mean_rpm));
    html.key_values(kv);
    figures.push_back(phase_figure("fig_4_9_throttle", "throttle phase", r.throttle_run->trace, false));
  }
  html.heading("Power phase (Fig. 4.11)");
  std::vector<std::pair<std::string, std::string>> kv{
      {"cadence mean / rms error [rpm]",
       fmt::format("{:.2f} / {:.3f}", r.cadence.mean_rpm, r.cadence.rms_error_rpm)},
      {"rider power rms error [W]", fmt::format("{:.2f}", r.rider_power.rms_error_W)},
      {"motor power, mean [W]", fmt::format("{:.2f}", r.motor_power_W)}};
  for (const TrikePowerPlateau& p : r.rider_power.plateaus)
    kv.emplace_back(fmt::format("{:.0f}..{:.0f} s, W_r {:.1f} W", p.from_s, p.to_s, p.reference_W),
                    fmt::format("rider {:.2f} W, motor {:.2f} W, {:.0f} us", p.mean_W, p.motor_power_W,
                                p.pulse_width_us));
  html.key_values(kv);
  figures.push_back(phase_figure("fig_4_11_power", "power phase", r.power_run.trace, true));
  return finish_report(html, figures, out_dir, plots);
}

}  // namespace fesctl::sessions
