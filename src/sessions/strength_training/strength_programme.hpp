#pragma once
// The muscle-strengthening programme of the trike study (thesis §4.5, Table 4.4): open-loop
// stimulation at 20 Hz, knee extensors and flexors one after the other. Each phase ramps
// the pulse width up over 2 s, holds it 6 s, ramps it down over 2 s and pauses 2 s before
// the other group's phase; one cycle (quadriceps, then hamstrings) lasts 24 s. The current
// of each channel is constant (the intensity is the pulse width, as on the trike).
//
// pulses_at() is the per-tick decision: it allocates and throws nothing.
#include <span>
#include <string>
#include <vector>

#include "fesctl/stim/pulse.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::sessions {

struct StrengthPhaseTiming {
  double ramp_up_s = 2.0;
  double hold_s = 6.0;
  double ramp_down_s = 2.0;
  double pause_s = 2.0;
  double phase_s() const { return ramp_up_s + hold_s + ramp_down_s + pause_s; }
  double cycle_s() const { return 2.0 * phase_s(); }
};

struct StrengthChannel {
  std::string muscle;  ///< a quadriceps or hamstrings group, e.g. "left_hamstrings"
  stim::MuscleGroup group = stim::MuscleGroup::quadriceps;
  int channel = 0;
  double current_mA = 0.0;
  double pulse_width_us = 0.0;  ///< during the hold; ramps scale it
};

/// Where the programme is at a time.
struct StrengthState {
  stim::MuscleGroup group = stim::MuscleGroup::quadriceps;  ///< the phase's muscle group
  double envelope = 0.0;                                    ///< pulse-width factor in [0, 1]
  long cycle = 0;                                           ///< completed cycles before t
};

class StrengthProgramme {
 public:
  /// Throws std::invalid_argument naming the value: negative or non-finite times, a
  /// zero-length phase, a channel that is neither quadriceps nor hamstrings, a channel
  /// index out of range or used twice.
  StrengthProgramme(StrengthPhaseTiming timing, std::vector<StrengthChannel> channels);

  StrengthState state_at(double t_s) const noexcept;
  /// The pulses of the tick at t_s for every stimulator channel: the active group's
  /// channels get {current, envelope x pulse width} (none while the envelope is 0), all
  /// others nothing. Returns the number of channels pulsed.
  int pulses_at(double t_s, std::span<stim::ChannelPulse, stim::kMaxStimChannels> out) const noexcept;

  const StrengthPhaseTiming& timing() const noexcept { return timing_; }
  const std::vector<StrengthChannel>& channels() const noexcept { return channels_; }

 private:
  StrengthPhaseTiming timing_;
  std::vector<StrengthChannel> channels_;
};

/// One row of Table 4.4.
struct WeeklyRegime {
  int first_week = 1, last_week = 1;
  int bouts_per_day = 2;
  double bout_min = 15.0;
  std::string alternative;  ///< e.g. "1x60 min"
  std::string comment;
};
/// Table 4.4, in order.
const std::vector<WeeklyRegime>& strength_schedule();
/// The row for a week of the one-year programme; throws std::invalid_argument naming the
/// week when it is outside 1..52.
const WeeklyRegime& regime_for_week(int week);

}  // namespace fesctl::sessions
