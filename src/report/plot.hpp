#pragma once
// A plot description independent of the tool that draws it: panels of x/y series with
// labels, optional logarithmic x axis (Bode plots) and optional fixed y range. A Figure
// stacks panels vertically sharing the figure's size (cadence above pulse width, as in
// seed 000 Bild 9-11).
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fesctl::report {

struct Series {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines";  ///< gnuplot style: lines, steps, points, linespoints
  std::string color;            ///< "" = automatic; otherwise e.g. "#1f77b4"
  double line_width = 1.5;
  bool dashed = false;
};

struct Panel {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  bool log_x = false;
  std::optional<std::pair<double, double>> y_range;
  std::optional<std::pair<double, double>> x_range;
  std::vector<Series> series;
  /// Vertical marker lines (e.g. the cadence frequency 5.24 rad/s in a Bode plot).
  std::vector<double> x_markers;
};

struct Figure {
  std::string name;  ///< file stem: letters, digits, '_' and '-' only
  std::vector<Panel> panels;
  int width_px = 900;
  int height_px = 420;
  /// Throws std::invalid_argument naming the problem (bad name, x/y size mismatch,
  /// non-positive x on a log axis, no panels).
  void validate() const;
};

}  // namespace fesctl::report
