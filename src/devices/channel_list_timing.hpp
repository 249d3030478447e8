#pragma once
// Channel-list timing of the RehaStim stimulators, checked before anything is sent.
//
// RehaStim (ScienceMode1), thesis §5.5.1:
//   t2 >= 1.5 ms * max(n_chA, n_chB)                                         (5.30)
//   t1 >= n_pg * t2 + 1.5 ms                                                 (5.31)
// with n_chA / n_chB the selected channels of module A (ch 1-4) / B (ch 5-8), n_pg the
// largest pulse group (1 single, 2 doublet, 3 triplet); t1 in 3..1023.5 ms and t2 in
// 3..16 ms, both in 0.5 ms steps.
//
// RehaStim2 (ScienceMode2 v1.24 §4.3): t1 = code*0.5 ms + 1 ms (code 1..2048, 0 selects the
// one-shot list), t2 = code*0.5 ms + 1.5 ms (code 0..255); firmware minimum 8 ms for both;
// t1 >= n_pg * t2; one 1.5 ms slot per selected channel with the modules processed one
// after the other, so t1 >= 1.5 ms * n_channels. When only single pulses are configured
// t2 is never used and is sent as max(t2, 8 ms).
//
// Both functions throw std::invalid_argument naming the violated constraint and values.
#include <cstdint>

#include "fesctl/devices/stimulator.hpp"

namespace fesctl::devices {

struct ChannelListCodes {
  std::uint16_t main_time_code = 0;   ///< t1 code (0 = one-shot)
  std::uint8_t group_time_code = 0;   ///< t2 code
  std::uint8_t active_mask = 0;       ///< bit0 = channel 1
  std::uint8_t low_frequency_mask = 0;
  int active_count = 0;
};

/// n_pg of (5.31): 1, 2 or 3.
int pulse_group_size(PulseMode mode) noexcept;

ChannelListCodes check_sm1_channel_list(const ChannelListConfig& config);
ChannelListCodes check_sm2_channel_list(const ChannelListConfig& config);

}  // namespace fesctl::devices
