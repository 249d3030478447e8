#pragma once
// The isotonic cadence-control session (seed 000 §3-4, thesis §6.3, Fig. 4.10), end to
// end on one set of devices, as a script of typed stages on the shared cycling rig:
//   1. Test PRBS  open-loop PRBS pulse width at constant resistance (seed 000 §4.1)
//   2. identification of the pulse-width -> cadence model (isotonic_identification.hpp)
//   3. LQG design with S_d at the reference cadence and R_d = Delta, and the same without
//      S_d for comparison (isotonic_design.hpp); the session stops here when the design
//      with S_d fails its margins
//   4. Test CT    reference steps 40 <-> 60 rpm at constant resistance (Bild 10)
//   5. Test DR    constant reference, resistance decreased and increased (Bild 11)
//   6. Tests CT and DR again with the controller without S_d
// Writes <out>/summary.json (IsotonicSummary::to_json), <out>/session.log (everything
// shown on the terminal), <out>/logs/<trial>.csv|.mat (every signal, journalled while it
// runs), <out>/plots/*.svg and <out>/report.html. Same configuration and seed -> the same
// numbers.
#include <atomic>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/common/cycling_rig.hpp"
#include "fesctl/sessions/common/session_devices.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/common/session_stages.hpp"
#include "fesctl/sessions/common/trial_record.hpp"
#include "fesctl/sessions/isotonic/isotonic_config.hpp"
#include "fesctl/sessions/isotonic/isotonic_design.hpp"
#include "fesctl/sessions/isotonic/isotonic_evaluation.hpp"
#include "fesctl/sessions/isotonic/isotonic_identification.hpp"

namespace fesctl::sessions {

struct IsotonicSessionOptions {
  std::string out_dir;
  std::ostream* progress = nullptr;   ///< terminal progress (nullptr: quiet)
  bool plots = true;                  ///< render figures with gnuplot (when installed)
  /// Operator stop (e.g. set by the CLI's SIGINT handler): the running trial stops
  /// stimulation at its next tick, no further trial is started, summary and report are
  /// still written.
  const std::atomic<bool>* stop_flag = nullptr;
  std::string command = "session isotonic-cadence";  ///< recorded in the summary
};

/// Loop timing of one trial (the only numbers that differ between runs with one seed).
struct TrialTiming {
  std::int64_t ticks = 0;
  double tick_compute_mean_us = 0.0, tick_compute_max_us = 0.0;
  long overruns = 0;
  /// Wake-up lateness of the ticks (wall clock only; 0 in simulation): p50, p99, maximum.
  double tick_lateness_p50_us = 0.0, tick_lateness_p99_us = 0.0, tick_lateness_max_us = 0.0;
  std::int64_t missed_ticks = 0;     ///< ticks skipped by the missed-tick policy (runtime)
  bool loop_realtime = false;        ///< the loop thread ran at SCHED_FIFO
  std::size_t log_rows_dropped = 0;  ///< rows the recorder's ring refused (not in the journal)
  double wall_time_s = 0.0, speed_vs_real_time = 0.0;
  std::optional<std::pair<double, bool>> spin_up;  ///< hardware: (spin_up_s, spun_up)
  nlohmann::json to_json() const;
};
TrialTiming trial_timing(const TrialRecord& rec);

/// Every number the session computed; to_json() is summary.json (docs/sessions.md).
struct IsotonicSummary {
  SessionHeader header{"isotonic-cadence", "session isotonic-cadence"};
  std::string subject, devices;
  double link_latency_s = 0.0;
  std::uint64_t seed = 0;
  double Ts_s = 0.0;
  IsotonicConfig config;  ///< the effective configuration, echoed as "config"
  TrialOutcome prbs;
  std::optional<IdentificationResult> model;
  std::optional<CadenceController> with_sd, without_sd;
  std::optional<TrackingEvaluation> ct, ct_without_sd;
  std::optional<RejectionEvaluation> dr, dr_without_sd;
  bool ripple_evaluated = false;  ///< the design was accepted: "ripple" is reported
  std::optional<RippleEvaluation> ripple_with_sd, ripple_without_sd;
  bool model_accepted = false;
  bool design_accepted = false;
  bool all_trials_completed = false;  ///< no trial that ran was stopped
  /// What ran and what did not, and why; "all_tests_completed" is true only when every
  /// planned test ran to its end.
  SessionStages stages;
  struct SimulationState {
    double mean_muscle_fitness_at_end = 0.0, simulated_time_s = 0.0;
  };
  std::optional<SimulationState> simulation;
  std::vector<std::pair<std::string, TrialTiming>> timing;  ///< in the order the trials ran
  /// The trials that ran and how each ended ("end_of_test" when completed), in order.
  std::vector<std::pair<std::string, std::string>> stop_reasons() const;
  nlohmann::json to_json() const;
};

/// The recorded signals of every trial that ran (the report's figures).
struct IsotonicTrials {
  TrialRecord prbs;
  std::optional<TrialRecord> ct, dr, ct_without_sd, dr_without_sd;
};

struct IsotonicSessionResult {
  IsotonicSummary summary;
  IsotonicTrials trials;
  nlohmann::json document;  ///< summary.to_json(): what summary.json holds and --json prints
  std::string summary_path, report_path, log_path;
  bool prbs_completed = false;   ///< false: the session ended before identification
  std::string prbs_stop_reason;  ///< how Test PRBS ended ("end_of_test" when completed)
  bool model_accepted = false;
  std::string model_refusal;  ///< why the identified model was refused (model_acceptance.hpp)
  bool design_accepted = false;
  std::string design_refusal;    ///< why the design with S_d failed its margins
  bool all_trials_completed = false;
};

/// The devices of `--devices spec` for this configuration, opened by the command line:
/// "sim" is the file's virtual subject (seeded by config.seed); hardware is checked for
/// what the session needs (a stimulator, a crank, the channels in the file, the RehaStim
/// channel-list timing, the MOTOmed's speed range) before any port is opened. Throws
/// std::invalid_argument naming the offending value.
/// Every limit of the file a stimulator must be able to deliver, named by its key
/// (safety limits, stimulation frequency, channel count and currents); checked against
/// the selected device's range before any port is opened.
std::vector<devices::StimulationLimit> stimulation_limits(const IsotonicConfig& config);
SessionDevices open_isotonic_devices(const IsotonicConfig& config, const std::string& spec);

/// The cycling rig of the session on `devices`: the file's (or the virtual subject's)
/// stimulation pattern, safety limits, spin-up, and the nominal resistance (the file's,
/// else the virtual subject's brake, else 1 device unit).
CyclingRig isotonic_rig(const IsotonicConfig& config, SessionDevices& devices, const std::string& log_dir,
                        const std::atomic<bool>* stop_flag = nullptr);

/// Runs the session on `devices`. Configuration problems throw std::invalid_argument
/// before any stimulation; a refused design returns design_accepted = false (summary and
/// report are still written).
IsotonicSessionResult run_isotonic_session(IsotonicConfig config, SessionDevices& devices,
                                           const IsotonicSessionOptions& options);

/// The stimulation pattern of the session: the file's channels when given, else the
/// virtual subject's own pattern; decisions every Ts (seed 000 §2.3).
stim::PatternSettings session_pattern(const IsotonicConfig& config, const stim::PatternSettings* subject_pattern);

}  // namespace fesctl::sessions
