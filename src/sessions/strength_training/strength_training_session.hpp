#pragma once
// The muscle-strengthening trainer (thesis §4.5, Table 4.4) as a session on the stimulator
// of `--devices` (the simulated one drives the virtual cyclist; a RehaStim through the
// device registry): one bout of the programme of strength_programme.hpp, a tick every
// stimulation period, for the bout length of the week (or bout_min).
//
// Writes <out>/summary.json (StrengthTrainingResult::to_json), <out>/session.log,
// <out>/logs/bout.csv (every tick: time, group, envelope, pulse widths; simulated: the
// muscles' activation and fitness), flushed as it runs, <out>/plots/strength_programme.svg
// (the first two cycles) and <out>/report.html with Table 4.4.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/strength_training/strength_training_config.hpp"

namespace fesctl::sessions {

struct StrengthMuscleRecord {
  std::string muscle;
  int channel = 0;
  double current_mA = 0.0;
  long pulses = 0;                  ///< pulses sent on the channel
  double stimulated_s = 0.0;        ///< time with a pulse width above 0
  double max_pulse_width_us = 0.0;  ///< largest pulse width sent
  /// Simulated: the muscle's fitness at the end of the bout (1 = fresh).
  std::optional<double> fitness_at_end;
  nlohmann::json to_json() const;
};

struct StrengthTrainingResult {
  SessionHeader header{"strength-training", "session strength-training"};
  std::string subject, devices;
  std::uint64_t seed = 0;
  int week = 1;
  WeeklyRegime regime;
  double bout_s = 0.0;     ///< planned
  double elapsed_s = 0.0;  ///< run
  long ticks = 0;
  long cycles_completed = 0;  ///< full quadriceps + hamstrings cycles
  std::vector<StrengthMuscleRecord> muscles;
  bool completed = false;
  std::string stop_reason;  ///< "end_of_bout" when completed
  std::vector<std::string> journals, figures;
  nlohmann::json config;
  nlohmann::json to_json() const;
};

SessionDefinition strength_training_session();

}  // namespace fesctl::sessions
