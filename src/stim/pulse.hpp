#pragma once
// The pulse vocabulary shared by the patterns that decide pulses (stim/), the virtual
// patients that receive them (plants/) and the stimulators that deliver them (devices/):
// one channel's pulse and the channel-list configuration a stimulator is started with.
// It lives here, below devices/, so that stim/ and plants/ never include a device header.
#include <array>
#include <cstdint>

namespace fesctl::stim {

inline constexpr int kMaxStimChannels = 8;

/// Pulse shape per channel in channel-list mode (thesis §5.5: single, doublet, triplet).
enum class PulseMode : std::uint8_t { single = 0, doublet = 1, triplet = 2 };

/// One channel's pulse for the next stimulation period.
struct ChannelPulse {
  double current_mA = 0.0;
  double pulse_width_us = 0.0;
  PulseMode mode = PulseMode::single;
};

/// Channel-list configuration (thesis (5.30)-(5.31)): the channels in use, the main period
/// between pulse groups, and the inter-pulse period for doublets/triplets.
struct ChannelListConfig {
  std::array<bool, kMaxStimChannels> active{};
  double main_period_ms = 50.0;  ///< stimulation period, 1/f_stim
  double group_period_ms = 5.0;  ///< spacing of pulses inside a doublet/triplet
  int low_frequency_factor = 0;  ///< channels stimulated only every (n+1)-th period
  /// Largest pulse group update() may ask for (n_pg of thesis (5.31)); the timing
  /// constraints are checked for it at start(), and a larger mode in update() is a
  /// limit violation.
  PulseMode max_pulse_mode = PulseMode::single;
  /// One-shot channel list: the list is processed once per update() (the caller times
  /// the main period); main_period_ms is then only the expected update interval.
  bool one_shot = false;
  /// Channels (index) stimulated at the low frequency only.
  std::array<bool, kMaxStimChannels> low_frequency{};
};

}  // namespace fesctl::stim
