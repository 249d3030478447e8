#include "fesctl/report/gnuplot_renderer.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

extern char** environ;

namespace fesctl::report {

namespace {

/// gnuplot single-quoted string: only '' needs escaping.
std::string gp_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (c != '\n') out += c;
  }
  return out + "'";
}

/// Enhanced-text titles: escape the characters gnuplot treats as markup.
std::string label(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') out += "\\";
    out += c;
  }
  return gp_quoted(out);
}

}  // namespace

bool gnuplot_available() {
  std::FILE* p = popen("gnuplot --version 2>/dev/null", "r");
  if (p == nullptr) return false;
  char buf[64];
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  return pclose(p) == 0 && got;
}

std::string gnuplot_script(const Figure& figure, const std::string& output_path,
                           const std::string& format) {
  figure.validate();
  std::string s;
  const int height = figure.height_px * static_cast<int>(figure.panels.size());
  if (format == "svg") {
    s += fmt::format("set terminal svg size {},{} dynamic enhanced font 'Helvetica,12' background rgb 'white'\n",
                     figure.width_px, height);
  } else if (format == "png") {
    s += fmt::format("set terminal pngcairo size {},{} enhanced font 'Helvetica,11' background rgb 'white'\n",
                     figure.width_px, height);
  } else {
    throw std::invalid_argument(fmt::format("figure format '{}' is not svg or png", format));
  }
  s += "set output " + gp_quoted(output_path) + "\n";
  s += "set grid lc rgb '#dddddd'\nset key top right box opaque\nset datafile missing 'nan'\n";
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    for (std::size_t i = 0; i < panel.series.size(); ++i) {
      const Series& ser = panel.series[i];
      s += fmt::format("$d{}_{} << EOD\n", p, i);
      for (std::size_t k = 0; k < ser.x.size(); ++k) {
        if (std::isfinite(ser.x[k]) && std::isfinite(ser.y[k])) {
          s += fmt::format("{:.9g} {:.9g}\n", ser.x[k], ser.y[k]);
        } else {
          s += "\n";  // a gap in the line
        }
      }
      s += "EOD\n";
    }
  }
  if (figure.panels.size() > 1) {
    s += fmt::format("set multiplot layout {},1\n", figure.panels.size());
  }
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    s += "set title " + label(panel.title) + "\n";
    s += "set xlabel " + label(panel.xlabel) + "\n";
    s += "set ylabel " + label(panel.ylabel) + "\n";
    s += panel.log_x ? "set logscale x\nset format x '10^{%L}'\n" : "unset logscale x\nset format x '% g'\n";
    s += panel.y_range ? fmt::format("set yrange [{:.9g}:{:.9g}]\n", panel.y_range->first, panel.y_range->second)
                       : "set autoscale y\n";
    s += panel.x_range ? fmt::format("set xrange [{:.9g}:{:.9g}]\n", panel.x_range->first, panel.x_range->second)
                       : "set autoscale x\n";
    s += "unset arrow\n";
    for (double xm : panel.x_markers) {
      s += fmt::format("set arrow from {:.9g}, graph 0 to {:.9g}, graph 1 nohead lc rgb '#888888' dt 2\n", xm, xm);
    }
    if (panel.series.empty()) {
      s += "plot 1/0 notitle\n";
      continue;
    }
    s += "plot ";
    for (std::size_t i = 0; i < panel.series.size(); ++i) {
      const Series& ser = panel.series[i];
      if (i) s += ", \\\n     ";
      s += fmt::format("$d{}_{} using 1:2 with {} lw {:.3g}", p, i, ser.style, ser.line_width);
      if (!ser.color.empty()) s += " lc rgb " + gp_quoted(ser.color);
      if (ser.dashed) s += " dt 2";
      s += ser.title.empty() ? " notitle" : " title " + label(ser.title);
    }
    s += "\n";
  }
  if (figure.panels.size() > 1) s += "unset multiplot\n";
  s += "set output\n";
  return s;
}

void render_figure(const Figure& figure, const std::string& output_path, const std::string& format) {
  const std::string script = gnuplot_script(figure, output_path, format);
  // The script is kept next to the figure (restyle and re-run it by hand); gnuplot reads
  // a file much faster than a pipe.
  const std::string script_path = output_path + ".gp";
  {
    std::FILE* f = std::fopen(script_path.c_str(), "w");
    if (f == nullptr) throw std::runtime_error(fmt::format("figure '{}': cannot write '{}'", figure.name, script_path));
    const bool ok = std::fwrite(script.data(), 1, script.size(), f) == script.size();
    if (std::fclose(f) != 0 || !ok) {
      throw std::runtime_error(fmt::format("figure '{}': cannot write '{}'", figure.name, script_path));
    }
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  char arg0[] = "gnuplot";
  std::vector<char> arg1(script_path.begin(), script_path.end());
  arg1.push_back('\0');
  char* argv[] = {arg0, arg1.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error(fmt::format("figure '{}': cannot run gnuplot", figure.name));
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(fmt::format("figure '{}': gnuplot failed on '{}'", figure.name, script_path));
  }
  std::error_code ec;
  if (!std::filesystem::exists(output_path, ec) || std::filesystem::file_size(output_path, ec) == 0) {
    throw std::runtime_error(fmt::format("figure '{}': gnuplot wrote no '{}'", figure.name, output_path));
  }
}

}  // namespace fesctl::report
