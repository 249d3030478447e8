#pragma once
// The end of every session's report.html: its figures rendered beside it as SVG and embedded
// (or one warning when gnuplot is missing or --no-plots was given), then the file written.
#include <string>
#include <vector>

#include "fesctl/report/html_report.hpp"
#include "fesctl/report/plot.hpp"

namespace fesctl::sessions {

/// Renders each figure to out_dir/<name>.svg and embeds it when plots and gnuplot are
/// available, else adds the warning "no figures (...)"; writes out_dir/report.html and
/// returns its path. Throws std::runtime_error naming a file that cannot be written.
std::string finish_report(report::HtmlReport& html, const std::vector<report::Figure>& figures,
                          const std::string& out_dir, bool plots);

}  // namespace fesctl::sessions
