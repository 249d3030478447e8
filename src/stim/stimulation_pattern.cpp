#include "fesctl/stim/stimulation_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::stim {
namespace {

constexpr int kSaturated = 1 << 20;

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string channel_field(const ChannelSettings& c, const char* field) {
  return "pattern channel '" + c.name + "' " + field;
}

int saturating_increment(int n) noexcept { return n >= kSaturated ? kSaturated : n + 1; }

}  // namespace

const char* to_string(MuscleGroup group) noexcept {
  switch (group) {
    case MuscleGroup::quadriceps: return "quadriceps";
    case MuscleGroup::hamstrings: return "hamstrings";
    case MuscleGroup::gluteus: return "gluteus";
    case MuscleGroup::other: return "other";
  }
  return "other";
}

const char* to_string(Side side) noexcept { return side == Side::left ? "left" : "right"; }

MuscleGroup parse_muscle_group(const std::string& text) {
  for (MuscleGroup g : {MuscleGroup::quadriceps, MuscleGroup::hamstrings, MuscleGroup::gluteus,
                        MuscleGroup::other}) {
    if (text == to_string(g)) return g;
  }
  fail("unknown muscle group '" + text + "' (quadriceps, hamstrings, gluteus, other)");
}

Side parse_side(const std::string& text) {
  if (text == "right") return Side::right;
  if (text == "left") return Side::left;
  fail("unknown side '" + text + "' (right, left)");
}

double PatternSettings::stimulation_period_s() const {
  return decision_period_s * stimulation_period_decisions;
}

void PatternSettings::validate() const {
  if (!std::isfinite(decision_period_s) || decision_period_s <= 0.0) {
    fail("pattern decision_period_s must be finite and > 0, got " +
         std::to_string(decision_period_s));
  }
  if (stimulation_period_decisions < 1) {
    fail("pattern stimulation_period_decisions must be >= 1, got " +
         std::to_string(stimulation_period_decisions));
  }
  if (onset_ramp_pulses < 0) {
    fail("pattern onset_ramp_pulses must be >= 0, got " + std::to_string(onset_ramp_pulses));
  }
  if (channels.size() > static_cast<std::size_t>(kMaxStimChannels)) {
    fail("pattern has " + std::to_string(channels.size()) + " channels, at most " +
         std::to_string(kMaxStimChannels) + " allowed");
  }
  std::array<bool, kMaxStimChannels> used{};
  const double frequency_Hz = 1.0 / stimulation_period_s();
  for (const ChannelSettings& c : channels) {
    try {
      c.limits.validate();
    } catch (const std::invalid_argument& e) {
      fail(channel_field(c, "limits: ") + e.what());
    }
    if (c.channel < 0 || c.channel >= kMaxStimChannels) {
      fail(channel_field(c, "channel") + " must be in 0.." + std::to_string(kMaxStimChannels - 1) +
           ", got " + std::to_string(c.channel));
    }
    if (used[static_cast<std::size_t>(c.channel)]) {
      fail(channel_field(c, "channel") + " " + std::to_string(c.channel) + " is used twice");
    }
    used[static_cast<std::size_t>(c.channel)] = true;
    if (!std::isfinite(c.start_rad)) fail(channel_field(c, "start angle") + " is not finite");
    if (!std::isfinite(c.stop_rad)) fail(channel_field(c, "stop angle") + " is not finite");
    if (!std::isfinite(c.current_mA) || c.current_mA < 0.0) {
      fail(channel_field(c, "current_mA") + " must be finite and >= 0, got " +
           std::to_string(c.current_mA));
    }
    if (c.current_mA > c.limits.max_current_mA) {
      fail(channel_field(c, "current_mA") + " " + std::to_string(c.current_mA) +
           " exceeds its limit max_current_mA = " + std::to_string(c.limits.max_current_mA));
    }
    if (!std::isfinite(c.latency_s) || c.latency_s < 0.0) {
      fail(channel_field(c, "latency_s") + " must be finite and >= 0, got " +
           std::to_string(c.latency_s));
    }
    if (frequency_Hz > c.limits.max_frequency_Hz * (1.0 + 1e-12)) {
      fail(channel_field(c, "stimulation frequency") + " " + std::to_string(frequency_Hz) +
           " Hz exceeds its limit max_frequency_Hz = " + std::to_string(c.limits.max_frequency_Hz));
    }
  }
}

StimulationPattern::StimulationPattern(PatternSettings settings) : settings_(std::move(settings)) {
  settings_.validate();
  state_.resize(settings_.channels.size());
}

void StimulationPattern::reset() noexcept {
  for (ChannelState& s : state_) s = ChannelState{};
}

std::array<double, 2> StimulationPattern::dynamic_interval(std::size_t i,
                                                           double cadence_rpm) const noexcept {
  const ChannelSettings& c = settings_.channels[i];
  const double shift_rad = c.latency_s * rpm_to_rad_s(cadence_rpm);  // T_L omega, (4.4)
  return {wrap_angle(c.start_rad - shift_rad), wrap_angle(c.stop_rad - shift_rad)};
}

int StimulationPattern::decide(double crank_angle_rad, double cadence_rpm, double pulse_width_us,
                               std::span<ChannelPulse, kMaxStimChannels> out) noexcept {
  for (ChannelPulse& p : out) p = ChannelPulse{};
  const bool valid = std::isfinite(crank_angle_rad) && std::isfinite(cadence_rpm);
  const int period = settings_.stimulation_period_decisions;
  const int ramp = settings_.onset_ramp_pulses;
  int fired = 0;
  for (std::size_t i = 0; i < state_.size(); ++i) {
    const ChannelSettings& c = settings_.channels[i];
    ChannelState& s = state_[i];
    s.decisions_since_pulse = saturating_increment(s.decisions_since_pulse);
    s.decisions_since_left = saturating_increment(s.decisions_since_left);
    bool inside = false;
    if (valid) {
      const std::array<double, 2> interval = dynamic_interval(i, cadence_rpm);
      inside = in_crank_interval(crank_angle_rad, interval[0], interval[1]);
    }
    if (!inside) {
      if (s.was_inside) s.decisions_since_left = 0;  // the interval was left now
      s.was_inside = false;
      s.active = false;
      continue;
    }
    s.was_inside = true;
    if (!s.active) {
      // §5.5.3: no re-activation within one stimulation period after leaving.
      if (settings_.inhibit_reactivation && s.decisions_since_left < period) continue;
      s.active = true;
      s.pulses_in_activation = 0;
    }
    if (s.decisions_since_pulse < period) continue;  // at most one pulse per period
    double width_us = pulse_width_us;
    if (s.pulses_in_activation < ramp) {  // §5.5.2 gradual onset
      width_us *= static_cast<double>(s.pulses_in_activation + 1) / static_cast<double>(ramp + 1);
    }
    const ChannelPulse pulse =
        clamp_pulse(ChannelPulse{c.current_mA, width_us, c.mode}, c.limits);
    s.decisions_since_pulse = 0;
    ++s.pulses_in_activation;
    if (pulse.pulse_width_us > 0.0 && pulse.current_mA > 0.0) {
      out[static_cast<std::size_t>(c.channel)] = pulse;
      ++fired;
    }
  }
  return fired;
}

}  // namespace fesctl::stim
