#pragma once
// Draws a Figure with gnuplot (Debian gnuplot-nox: svg and pngcairo terminals): a script
// with the data inline ($data << EOD blocks, gnuplot >= 5) is written next to the figure
// (<figure>.gp, to restyle and re-run by hand) and run by `gnuplot` (spawned directly, no
// shell).
#include <string>

#include "fesctl/report/plot.hpp"

namespace fesctl::report {

/// True when a gnuplot program can be run.
bool gnuplot_available();

/// The gnuplot script that draws `figure` into `output_path` ("svg" or "png").
/// Exposed for tests and for users who want to restyle a plot by hand.
std::string gnuplot_script(const Figure& figure, const std::string& output_path,
                           const std::string& format);

/// Writes the figure as an SVG (or PNG) file and its script as <output_path>.gp. Throws std::runtime_error naming the figure
/// when gnuplot fails or is missing, std::invalid_argument when the figure is invalid.
void render_figure(const Figure& figure, const std::string& output_path,
                   const std::string& format = "svg");

}  // namespace fesctl::report
