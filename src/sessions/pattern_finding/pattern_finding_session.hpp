#pragma once
// Isometric pattern finding (thesis §4.4.3, seed 000 §2.2) as a session: the crank is held
// at discrete angles inside each muscle's geometric interval (Table 4.3, stim::
// propose_pattern without margins), one muscle group at a time is stimulated at its test
// current and the tangential pedal force is read (devices/isometric_dynamometer.hpp; the
// virtual dynamometer on the virtual cyclist with --devices sim). The sub-intervals with
// worthwhile force and little co-activation become the static intervals, the currents are
// evened out between the sides (isometric_analysis.hpp), and the result is a pattern file.
//
// Writes <out>/summary.json (PatternFindingResult::to_json), <out>/pattern.toml,
// <out>/session.log, <out>/logs/<muscle>.csv (every tick of every measurement, flushed as
// it runs), <out>/plots/isometric_forces.svg and static_pattern.svg (Fig. 4.8(a) / seed 000
// Bild 6(a)), <out>/report.html.
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/devices/isometric_dynamometer.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/pattern_finding/isometric_analysis.hpp"
#include "fesctl/sessions/pattern_finding/pattern_finding_config.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::sessions {

class CsvJournal;
class SessionLog;

/// Everything measured and decided for one muscle group.
struct MuscleMeasurement {
  std::string muscle;
  int channel = 0;
  double test_current_mA = 0.0;
  double geometric_start_deg = 0.0, geometric_stop_deg = 0.0;  ///< Table 4.3
  std::vector<IsometricPoint> points;
  KeptInterval kept;
  double check_current_mA = 0.0, check_force_N = 0.0;  ///< the second current at the best angle
  ForceCurrentLine line;
  double target_force_N = 0.0;                ///< the weaker side's peak force of the group
  std::optional<double> proposed_current_mA;  ///< nullopt: the line was not usable
  nlohmann::json to_json() const;
};

struct PatternFindingResult {
  SessionHeader header{"pattern-finding", "session pattern-finding"};
  std::string subject, devices;
  std::uint64_t seed = 0;
  std::vector<MuscleMeasurement> muscles;
  stim::PatternSettings pattern;  ///< the refined static pattern (pattern.toml)
  std::string pattern_path;
  /// Every muscle got a kept interval and a current; false: the pattern lacks a muscle.
  bool all_muscles_found = false;
  bool completed = false;   ///< every measurement ran (no fault, no operator stop)
  std::string stop_reason;  ///< why not completed
  std::vector<std::string> journals, figures;
  nlohmann::json config;
  nlohmann::json to_json() const;
};

/// The procedure on any stimulator and dynamometer: measures, analyses and returns the
/// result (pattern_path and figures are left empty). Throws std::invalid_argument for a
/// muscle outside Table 4.3 and std::runtime_error when the stimulator refuses to start.
PatternFindingResult find_pattern(const PatternFindingConfig& config, const stim::RiderGeometry& geometry,
                                  devices::Stimulator& stimulator, devices::IsometricDynamometer& dynamometer,
                                  SessionLog& log, CsvJournal& journal,
                                  const std::atomic<bool>* stop_flag = nullptr);

/// The figures (Fig. 4.8(a)) into <out_dir>/plots; the names of the files written.
std::vector<std::string> write_pattern_finding_plots(const PatternFindingResult& result,
                                                     const std::string& out_dir);

SessionDefinition pattern_finding_session();

}  // namespace fesctl::sessions
