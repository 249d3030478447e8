#pragma once
// What a session registers (src/sessions/session_registry.cpp lists one line per session)
// and what the shared command line `fesctl session <name> FILE --out DIR [--replace]
// [--devices SPEC] [--seed K] [--json] [--quiet] [--no-plots]` hands it
// (apps/fesctl/cmd_session.cpp). The command line prepares --out before the session runs
// (output_folder.hpp: a non-empty folder is refused unless --replace).
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace fesctl::sessions {

/// The exit codes of every session.
enum class SessionExit : int {
  ok = 0,
  bad_input = 1,        ///< bad configuration or devices: nothing was stimulated (an exception);
                        ///< also a summary with a non-finite number (the command line)
  design_refused = 2,   ///< a design failed its margins, no closed-loop trial was run
  model_refused = 2,    ///< the identified model did not converge or fits below the file's
                        ///< identification.min_fit_percent (model_acceptance.hpp); no design
  trial_stopped = 3,    ///< the safety supervisor stopped a trial
  operator_stop = 130,  ///< Ctrl-C / SIGTERM
};

/// The shared options of `fesctl session <name>`.
struct SessionRequest {
  std::string config_path;
  std::string out_dir;
  std::string devices = "sim";
  std::optional<std::uint64_t> seed;  ///< overrides the file's seed
  std::ostream* progress = nullptr;   ///< terminal progress (nullptr: quiet)
  bool plots = true;                  ///< render figures with gnuplot (when installed)
  /// Operator stop (set by the command line's SIGINT handler): the running trial stops
  /// stimulation at its next tick, no further trial starts, the summary is still written.
  const std::atomic<bool>* stop_flag = nullptr;
  std::string command;  ///< "session <name>", recorded in the summary
};

struct SessionOutcome {
  nlohmann::json document;  ///< exactly what was written to summary_path
  std::string summary_path;
  std::string report_path;  ///< empty when the session writes no HTML report
  SessionExit exit = SessionExit::ok;
  std::string message;      ///< why exit != ok, for the terminal
};

struct SessionDefinition {
  std::string name;         ///< `fesctl session <name>`
  std::string description;  ///< one line, for --help and `session list`
  /// Options of this session beyond the shared ones (may be empty).
  std::function<void(CLI::App&)> add_options;
  /// Runs the session; throws std::invalid_argument for bad configuration or devices.
  std::function<SessionOutcome(const SessionRequest&)> run;
};

/// Every registered session, in the order of src/sessions/session_registry.cpp.
const std::vector<SessionDefinition>& session_registry();

}  // namespace fesctl::sessions
