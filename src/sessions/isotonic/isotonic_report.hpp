#pragma once
// The HTML report of the isotonic session: the plots a researcher looks at first (seed 000
// Bild 9-12, thesis Fig. 6.2-6.5) and the session's typed results in tables.
#include <string>

#include "fesctl/sessions/isotonic/isotonic_config.hpp"
#include "fesctl/sessions/isotonic/isotonic_session.hpp"

namespace fesctl::sessions {

/// Writes <out_dir>/plots/*.svg (when plots and gnuplot is installed) and
/// <out_dir>/report.html; returns the report path.
std::string write_isotonic_report(const IsotonicSummary& summary, const IsotonicTrials& trials,
                                  const IsotonicConfig& config, const std::string& out_dir, bool plots);

}  // namespace fesctl::sessions
