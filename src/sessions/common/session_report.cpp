#include "fesctl/sessions/common/session_report.hpp"

#include "fesctl/report/gnuplot_renderer.hpp"

namespace fesctl::sessions {

std::string finish_report(report::HtmlReport& html, const std::vector<report::Figure>& figures,
                          const std::string& out_dir, bool plots) {
  const bool draw = plots && report::gnuplot_available();
  for (const report::Figure& f : figures) {
    const std::string path = out_dir + "/" + f.name + ".svg";
    if (draw) {
      report::render_figure(f, path, "svg");
      html.figure(path, f.name);
    }
  }
  if (!draw) html.warning("no figures (gnuplot not installed or --no-plots)");
  std::string path = out_dir + "/report.html";
  html.write(path);
  return path;
}

}  // namespace fesctl::sessions
