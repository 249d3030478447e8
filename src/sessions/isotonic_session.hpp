#pragma once
// The isotonic cadence-control session (seed 000 §3-4, thesis §6.3, Fig. 4.10), end to
// end on one set of devices:
//   1. Test PRBS  open-loop PRBS pulse width at constant resistance (seed 000 §4.1)
//   2. identification of the pulse-width -> cadence model (isotonic_identification.hpp)
//   3. LQG design with S_d at the reference cadence and R_d = Delta, and the same without
//      S_d for comparison (isotonic_design.hpp); the session stops here when the design
//      with S_d fails its margins
//   4. Test CT    reference steps 40 <-> 60 rpm at constant resistance (Bild 10)
//   5. Test DR    constant reference, resistance decreased and increased (Bild 11)
//   6. Tests CT and DR again with the controller without S_d
// Writes <out>/summary.json, <out>/session.log (everything shown on the terminal),
// <out>/logs/<test>.csv|.mat (every signal, journalled while it runs), <out>/plots/*.svg
// and <out>/report.html. Same configuration and seed -> the same numbers.
#include <atomic>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/isotonic_config.hpp"

namespace fesctl::sessions {

struct IsotonicSessionOptions {
  std::string out_dir;
  std::string devices = "sim";
  std::optional<std::uint64_t> seed;  ///< overrides the file's seed
  std::ostream* progress = nullptr;   ///< terminal progress (nullptr: quiet)
  bool plots = true;                  ///< render figures with gnuplot (when installed)
  /// Operator stop (e.g. set by the CLI's SIGINT handler): the running test stops
  /// stimulation at its next tick, no further test is started, summary and report are
  /// still written.
  const std::atomic<bool>* stop_flag = nullptr;
};

struct IsotonicSessionResult {
  nlohmann::json summary;
  std::string summary_path, report_path, log_path;
  bool prbs_completed = false;   ///< false: the session ended before identification
  std::string prbs_stop_reason;  ///< how Test PRBS ended ("end_of_test" when completed)
  bool design_accepted = false;
  std::string design_refusal;    ///< why the design with S_d failed its margins
  bool all_tests_completed = false;
};

/// Runs the session. Configuration and device problems throw std::invalid_argument before
/// any stimulation; a refused design returns design_accepted = false (summary and report
/// are still written).
IsotonicSessionResult run_isotonic_session(IsotonicConfig config, const IsotonicSessionOptions& options);

}  // namespace fesctl::sessions
