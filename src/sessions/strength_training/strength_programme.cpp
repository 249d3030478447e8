#include "fesctl/sessions/strength_training/strength_programme.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::sessions {

StrengthProgramme::StrengthProgramme(StrengthPhaseTiming timing, std::vector<StrengthChannel> channels)
    : timing_(timing), channels_(std::move(channels)) {
  const std::pair<const char*, double> times[] = {{"ramp_up_s", timing_.ramp_up_s},
                                                  {"hold_s", timing_.hold_s},
                                                  {"ramp_down_s", timing_.ramp_down_s},
                                                  {"pause_s", timing_.pause_s}};
  for (const auto& [key, value] : times) {
    if (!std::isfinite(value) || value < 0.0)
      throw std::invalid_argument(fmt::format("{} = {}: must be >= 0", key, value));
  }
  if (!(timing_.ramp_up_s + timing_.hold_s + timing_.ramp_down_s > 0.0))
    throw std::invalid_argument("ramp_up_s + hold_s + ramp_down_s = 0: the phase stimulates nothing");
  std::array<bool, stim::kMaxStimChannels> used{};
  for (const StrengthChannel& c : channels_) {
    if (c.group != stim::MuscleGroup::quadriceps && c.group != stim::MuscleGroup::hamstrings)
      throw std::invalid_argument(fmt::format(
          "channel muscle = '{}': the programme trains quadriceps and hamstrings (§4.5)", c.muscle));
    if (c.channel < 0 || c.channel >= stim::kMaxStimChannels)
      throw std::invalid_argument(
          fmt::format("channel = {} ({}): outside 0..{}", c.channel, c.muscle, stim::kMaxStimChannels - 1));
    if (used[static_cast<std::size_t>(c.channel)])
      throw std::invalid_argument(fmt::format("channel = {} ({}): used twice", c.channel, c.muscle));
    used[static_cast<std::size_t>(c.channel)] = true;
  }
}

StrengthState StrengthProgramme::state_at(double t_s) const noexcept {
  StrengthState s;
  if (!std::isfinite(t_s) || t_s < 0.0) return s;
  const double cycle = timing_.cycle_s(), phase = timing_.phase_s();
  s.cycle = static_cast<long>(std::floor(t_s / cycle));
  const double u = t_s - static_cast<double>(s.cycle) * cycle;
  s.group = u < phase ? stim::MuscleGroup::quadriceps : stim::MuscleGroup::hamstrings;
  const double v = u < phase ? u : u - phase;
  const double up = timing_.ramp_up_s, hold_end = up + timing_.hold_s,
               down_end = hold_end + timing_.ramp_down_s;
  if (v < up) {
    s.envelope = v / up;
  } else if (v < hold_end) {
    s.envelope = 1.0;
  } else if (v < down_end) {
    s.envelope = (down_end - v) / timing_.ramp_down_s;
  } else {
    s.envelope = 0.0;
  }
  s.envelope = std::clamp(s.envelope, 0.0, 1.0);
  return s;
}

int StrengthProgramme::pulses_at(double t_s,
                                 std::span<stim::ChannelPulse, stim::kMaxStimChannels> out) const noexcept {
  std::fill(out.begin(), out.end(), stim::ChannelPulse{});
  const StrengthState s = state_at(t_s);
  if (!(s.envelope > 0.0)) return 0;
  int n = 0;
  for (const StrengthChannel& c : channels_) {
    if (c.group != s.group) continue;
    out[static_cast<std::size_t>(c.channel)] = {c.current_mA, c.pulse_width_us * s.envelope,
                                                stim::PulseMode::single};
    ++n;
  }
  return n;
}

const std::vector<WeeklyRegime>& strength_schedule() {
  static const std::vector<WeeklyRegime> rows = {
      {1, 1, 2, 15.0, "",
       "on the bed, limited stimulation causing no leg movements but visible muscle contractions"},
      {2, 3, 2, 30.0, "",
       "on the bed; rolled-up towel under knees to allow only a slight lift of the shanks"},
      {4, 52, 2, 30.0, "1x60 min", "on a chair with increasing weights on the ankles of up to 2 kg per leg"},
  };
  return rows;
}

const WeeklyRegime& regime_for_week(int week) {
  for (const WeeklyRegime& r : strength_schedule()) {
    if (week >= r.first_week && week <= r.last_week) return r;
  }
  throw std::invalid_argument(fmt::format("week = {}: the programme runs weeks 1..52 (Table 4.4)", week));
}

}  // namespace fesctl::sessions
