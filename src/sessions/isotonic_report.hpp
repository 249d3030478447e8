#pragma once
// The HTML report of the isotonic session: the plots a researcher looks at first (seed 000
// Bild 9-12, thesis Fig. 6.2-6.5) and the numbers of summary.json in tables.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/isotonic_config.hpp"
#include "fesctl/sessions/isotonic_design.hpp"
#include "fesctl/sessions/isotonic_identification.hpp"
#include "fesctl/sessions/isotonic_rig.hpp"

namespace fesctl::sessions {

struct ReportInputs {
  const IsotonicConfig* config = nullptr;
  const nlohmann::json* summary = nullptr;
  TestRecord prbs;
  std::optional<IdentificationResult> identification;
  std::optional<CadenceController> with_sd, without_sd;
  std::optional<TestRecord> ct, dr, ct_without, dr_without;
};

/// Writes <out_dir>/plots/*.svg (when plots and gnuplot is installed) and
/// <out_dir>/report.html; returns the report path.
std::string write_isotonic_report(const ReportInputs& in, const std::string& out_dir, bool plots);

}  // namespace fesctl::sessions
