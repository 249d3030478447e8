#pragma once
// Crank-angle stimulation pattern (Schauer thesis §4.4.2-4.4.3, §5.5.2-5.5.3; seed 000 §2.2-2.3).
//
// Each channel stimulates one muscle group inside a static (zero-cadence) crank-angle
// interval [start, stop) with a fixed current; one common pulse width is applied to all
// channels (seed 000 §2.1), which makes the rider a single-input system w -> cadence.
//
// Dynamic correction (thesis (4.4)): at decision k the interval is rotated against the
// cycling direction by the latency T_L of the channel times the measured angular velocity,
//
//     phi_start(k) = phi_start,static - T_L omega(k),
//     phi_stop(k)  = phi_stop,static  - T_L omega(k).
//
// Decisions are taken from the sampled crank angle every decision_period_s (50 ms on the
// trike, §4.4.3; 5 ms on the ergometer, §5.5.3). A channel is activated as soon as a
// sampled angle lies in its rotated interval and is then pulsed every
// stimulation_period_decisions decisions (1 on the trike: one pulse per 50 ms decision;
// 10 on the ergometer: 20 Hz pulses from 5 ms checks). Because the crank moves
// Delta phi = omega Ts between decisions, the real stimulation starts later and stops
// earlier than specified and jitters from cycle to cycle (thesis Fig. 4.15, Fig. 4.19;
// seed 000 Bild 7). Options:
//  - onset ramp (§5.5.2): pulse j = 0, 1, ... of an activation gets the pulse width
//    w (j+1)/(n+1) while j < n = onset_ramp_pulses, then w;
//  - re-activation inhibition (§5.5.3): after a channel left its interval it cannot be
//    activated again for one stimulation period, so a noisy angle that enters and leaves
//    an interval quickly does not produce a high-frequency pulse train.
// A channel is never pulsed more often than once per stimulation period, and every pulse
// passes the channel's limits (channel_limits.hpp).
//
// decide() allocates and throws nothing.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fesctl/config/option.hpp"

#include "fesctl/stim/channel_limits.hpp"
#include "fesctl/stim/pulse.hpp"

namespace fesctl::stim {

enum class MuscleGroup : std::uint8_t { quadriceps = 0, hamstrings = 1, gluteus = 2, other = 3 };
enum class Side : std::uint8_t { right = 0, left = 1 };

const char* to_string(MuscleGroup group) noexcept;
const char* to_string(Side side) noexcept;
/// Parses "quadriceps", "hamstrings", "gluteus", "other"; throws naming the text.
MuscleGroup parse_muscle_group(const std::string& text);
/// Parses "right", "left"; throws naming the text.
Side parse_side(const std::string& text);

/// The muscle group / side a name such as "left_gluteus" names. Throws fesctl::InputError
/// naming the name when it names none: a misspelt "rigth_quadriceps" must not silently
/// become a right "other" muscle.
MuscleGroup muscle_group_named(const std::string& name);
Side side_named(const std::string& name);

/// The file names of MuscleGroup, Side and PulseMode values (config/option.hpp one_of()).
#define FESCTL_MUSCLE_GROUP_NAMES                                                                  \
  {{"quadriceps", ::fesctl::stim::MuscleGroup::quadriceps}, {"hamstrings", ::fesctl::stim::MuscleGroup::hamstrings}, \
   {"gluteus", ::fesctl::stim::MuscleGroup::gluteus}, {"other", ::fesctl::stim::MuscleGroup::other}}
#define FESCTL_SIDE_NAMES {{"right", ::fesctl::stim::Side::right}, {"left", ::fesctl::stim::Side::left}}

/// One stimulation channel (one muscle group on one side).
struct ChannelSettings {
  std::string name;              ///< e.g. "right_quadriceps"
  MuscleGroup muscle = MuscleGroup::other;
  Side side = Side::right;
  int channel = 0;               ///< stimulator channel index, 0 .. kMaxStimChannels-1
  double start_rad = 0.0;        ///< static interval start (zero cadence)
  double stop_rad = 0.0;         ///< static interval stop, in the cycling direction
  double current_mA = 0.0;       ///< fixed current of this channel
  double latency_s = 0.13;       ///< T_L in (4.4); seeds: 130 ms (trike), 150 ms (ergometer)
  PulseMode mode = PulseMode::single;
  ChannelLimits limits;

  /// One [[channel]] of a pattern file (angles in degrees, times in ms); config/option.hpp.
  template <class Archive>
  void Serialize(Archive* a) {
    constexpr double kDegPerRad = 57.295779513082320876798;  // 180 / pi
    a->Visit(FESCTL_NVP(name).required().doc("e.g. \"right_quadriceps\"; names the muscle and side unless given"));
    a->Visit(FESCTL_NVP(muscle)
                 .one_of(FESCTL_MUSCLE_GROUP_NAMES)
                 .default_from([this] { return muscle_group_named(name); }, "from the name"));
    a->Visit(FESCTL_NVP(side).one_of(FESCTL_SIDE_NAMES).default_from([this] { return side_named(name); }, "from the name"));
    a->Visit(FESCTL_NVP(channel)
                 .at_least(0)
                 .at_most(kMaxStimChannels - 1)
                 .default_from([a] { return static_cast<int>(a->array_index()); }, "position in the list")
                 .doc("stimulator channel"));
    a->Visit(config::option("start_deg", &start_rad).required().scaled(kDegPerRad).at_least(0).at_most(360).in_unit("deg").doc(
        "static interval start, 0 = cranks horizontal, right crank towards the hip"));
    a->Visit(config::option("stop_deg", &stop_rad).required().scaled(kDegPerRad).at_least(0).at_most(360).in_unit("deg").doc(
        "static interval stop, in the cycling direction"));
    a->Visit(FESCTL_NVP(current_mA)
                 .at_most(150)
                 .required()
                 .at_least(0)
                 .in_unit("mA")
                 .doc("fixed current (<= max_current_mA)"));
    a->Visit(config::option("latency_ms", &latency_s)
                 .at_most(10000)
                 .scaled(1e3)
                 .at_least(0)
                 .in_unit("ms")
                 .doc("latency T_L of (4.4)"));
    a->Visit(FESCTL_NVP(mode).one_of({{"single", PulseMode::single}, {"doublet", PulseMode::doublet}, {"triplet", PulseMode::triplet}}));
    a->Visit(config::option("max_current_mA", &limits.max_current_mA)
                 .at_most(150)
                 .above(0)
                 .in_unit("mA")
                 .doc("limit of every pulse"));
    a->Visit(config::option("max_pulse_width_us", &limits.max_pulse_width_us)
                 .at_most(1000)
                 .above(0)
                 .in_unit("us")
                 .doc("limit of every pulse"));
    a->Visit(config::option("max_frequency_Hz", &limits.max_frequency_Hz)
                 .at_most(100)
                 .above(0)
                 .in_unit("Hz")
                 .doc("limit of the pulse rate"));
  }
};

struct PatternSettings {
  std::vector<ChannelSettings> channels;
  double decision_period_s = 0.05;       ///< period of decide() calls
  int stimulation_period_decisions = 1;  ///< pulses every n decisions (period n * Ts)
  int onset_ramp_pulses = 0;             ///< §5.5.2; 0 = no ramp
  bool inhibit_reactivation = true;      ///< §5.5.3
  /// Stimulation period in seconds, decision_period_s * stimulation_period_decisions.
  double stimulation_period_s() const;
  /// Throws std::invalid_argument naming the field (with the channel name) and value:
  /// non-finite angles, negative/NaN current or latency, current above the channel limit,
  /// channel index out of range or used twice, stimulation frequency above a channel's
  /// max_frequency_Hz, non-positive periods, negative ramp; start_deg or stop_deg outside
  /// [0, 360] or equal (an empty interval); a muscle group and side used by two channels.
  void validate() const;

  /// A pattern file, or the [pattern] table of a subject file; config/option.hpp.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        config::option("decision_period_ms", &decision_period_s)
            .at_most(10000)
            .scaled(1e3)
            .above(0)
            .in_unit("ms")
            .doc("period of the decisions: 50 ms on the trike (§4.4.3), 5 ms on the ergometer (§5.5.3)"));
    a->Visit(
        FESCTL_NVP(stimulation_period_decisions).at_most(1000).at_least(1).doc("a pulse every n decisions"));
    a->Visit(FESCTL_NVP(onset_ramp_pulses)
                 .at_most(1000)
                 .at_least(0)
                 .doc("pulse-width ramp at activation onset (§5.5.2); 0 = none"));
    a->Visit(FESCTL_NVP(inhibit_reactivation).doc("no re-activation within one stimulation period (§5.5.3)"));
    a->Visit(config::option("channel", &channels).doc("one per stimulated muscle"));
  }
};

/// The stimulation pattern at run time.
class StimulationPattern {
 public:
  /// Validates the settings (throws std::invalid_argument).
  explicit StimulationPattern(PatternSettings settings);

  const PatternSettings& settings() const noexcept { return settings_; }

  /// One decision from the sampled crank angle and the measured cadence, for the common
  /// pulse width. Writes every stimulator channel of `out`: channels of the pattern that
  /// fire now get {current, pulse width, mode} (limited, ramped); all others get a pulse
  /// width of 0. Returns the number of channels that fire. A NaN angle or cadence fires
  /// nothing and ends every activation. Allocates and throws nothing.
  int decide(double crank_angle_rad, double cadence_rpm, double pulse_width_us,
             std::span<ChannelPulse, kMaxStimChannels> out) noexcept;

  /// Rotated (4.4) interval of pattern channel i at cadence_rpm: {start, stop} in [0, 2 pi).
  std::array<double, 2> dynamic_interval(std::size_t i, double cadence_rpm) const noexcept;
  /// Whether pattern channel i is in an activation after the last decision.
  bool active(std::size_t i) const noexcept { return state_[i].active; }
  /// Forget all activations (e.g. after a stop).
  void reset() noexcept;

 private:
  struct ChannelState {
    bool active = false;
    bool was_inside = false;
    int pulses_in_activation = 0;
    int decisions_since_pulse = 1 << 20;
    int decisions_since_left = 1 << 20;
  };
  PatternSettings settings_;
  std::vector<ChannelState> state_;
};

}  // namespace fesctl::stim
