#include "fesctl/devices/channel_list_timing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace fesctl::devices {
namespace {

// Period -> code with offset (t = code * 0.5 + offset); the period must lie on the 0.5 ms
// grid (rounding would silently change the controller's sample time).
int half_ms_code(double period_ms, double offset_ms, const char* name) {
  const double code = (period_ms - offset_ms) / 0.5;
  if (!std::isfinite(code) || std::abs(code - std::round(code)) > 1e-6) {
    throw std::invalid_argument(fmt::format(
        "ChannelListConfig: {} = {} ms is not on the device's 0.5 ms grid", name, period_ms));
  }
  return static_cast<int>(std::lround(code));
}

struct Counts {
  int a = 0, b = 0, total = 0;
  std::uint8_t mask = 0, lf_mask = 0;
};

Counts count_channels(const ChannelListConfig& c) {
  Counts n;
  for (int ch = 0; ch < kMaxStimChannels; ++ch) {
    if (!c.active[ch]) continue;
    (ch < 4 ? n.a : n.b) += 1;
    n.mask = static_cast<std::uint8_t>(n.mask | (1u << ch));
    if (c.low_frequency[ch]) n.lf_mask = static_cast<std::uint8_t>(n.lf_mask | (1u << ch));
  }
  n.total = n.a + n.b;
  if (n.total == 0) throw std::invalid_argument("ChannelListConfig: no active channel");
  if (c.low_frequency_factor < 0 || c.low_frequency_factor > 7) {
    throw std::invalid_argument(fmt::format(
        "ChannelListConfig: low_frequency_factor = {} outside 0..7", c.low_frequency_factor));
  }
  return n;
}

}  // namespace

int pulse_group_size(PulseMode mode) noexcept {
  switch (mode) {
    case PulseMode::single: return 1;
    case PulseMode::doublet: return 2;
    case PulseMode::triplet: return 3;
  }
  return 3;
}

ChannelListCodes check_sm1_channel_list(const ChannelListConfig& c) {
  const Counts n = count_channels(c);
  const double t1 = c.main_period_ms;
  const double t2 = c.group_period_ms;
  const int n_pg = pulse_group_size(c.max_pulse_mode);
  ChannelListCodes codes;
  codes.active_mask = n.mask;
  codes.low_frequency_mask = n.lf_mask;
  codes.active_count = n.total;
  if (!(t2 >= 3.0 && t2 <= 16.0)) {
    throw std::invalid_argument(fmt::format(
        "RehaStim channel list: group_period_ms t2 = {} outside 3..16 ms (thesis §5.5.1)", t2));
  }
  codes.group_time_code = static_cast<std::uint8_t>(half_ms_code(t2, 1.5, "group_period_ms"));
  const double t2_min = 1.5 * std::max(n.a, n.b);
  if (t2 < t2_min) {
    throw std::invalid_argument(fmt::format(
        "RehaStim channel list violates (5.30) t2 >= 1.5 ms * max(n_chA, n_chB): t2 = {} ms < "
        "1.5 * max({}, {}) = {} ms",
        t2, n.a, n.b, t2_min));
  }
  if (c.one_shot) {
    codes.main_time_code = 0;  // one-shot list (same coding as ScienceMode2; inferred)
    return codes;
  }
  if (!(t1 >= 3.0 && t1 <= 1023.5)) {
    throw std::invalid_argument(fmt::format(
        "RehaStim channel list: main_period_ms t1 = {} outside 3..1023.5 ms (thesis §5.5.1)",
        t1));
  }
  codes.main_time_code = static_cast<std::uint16_t>(half_ms_code(t1, 1.0, "main_period_ms"));
  const double t1_min = n_pg * t2 + 1.5;
  if (t1 < t1_min) {
    throw std::invalid_argument(fmt::format(
        "RehaStim channel list violates (5.31) t1 >= n_pg * t2 + 1.5 ms: t1 = {} ms < {} * {} + "
        "1.5 = {} ms",
        t1, n_pg, t2, t1_min));
  }
  return codes;
}

ChannelListCodes check_sm2_channel_list(const ChannelListConfig& c) {
  const Counts n = count_channels(c);
  const int n_pg = pulse_group_size(c.max_pulse_mode);
  double t2 = c.group_period_ms;
  if (n_pg == 1 && t2 < 8.0) t2 = 8.0;  // unused by single pulses
  ChannelListCodes codes;
  codes.active_mask = n.mask;
  codes.low_frequency_mask = n.lf_mask;
  codes.active_count = n.total;
  if (!(t2 >= 8.0 && t2 <= 129.0)) {
    throw std::invalid_argument(fmt::format(
        "RehaStim2 channel list: group_period_ms t2 = {} outside the firmware range 8..129 ms",
        t2));
  }
  codes.group_time_code = static_cast<std::uint8_t>(half_ms_code(t2, 1.5, "group_period_ms"));
  if (c.one_shot) {
    codes.main_time_code = 0;
    return codes;
  }
  const double t1 = c.main_period_ms;
  if (!(t1 >= 8.0 && t1 <= 1025.0)) {
    throw std::invalid_argument(fmt::format(
        "RehaStim2 channel list: main_period_ms t1 = {} outside the firmware range 8..1025 ms",
        t1));
  }
  codes.main_time_code = static_cast<std::uint16_t>(half_ms_code(t1, 1.0, "main_period_ms"));
  if (n_pg > 1 && t1 < n_pg * t2) {
    throw std::invalid_argument(fmt::format(
        "RehaStim2 channel list violates t1 >= n_pg * t2: t1 = {} ms < {} * {} ms", t1, n_pg, t2));
  }
  if (t1 < 1.5 * n.total) {
    throw std::invalid_argument(fmt::format(
        "RehaStim2 channel list violates t1 >= 1.5 ms * n_channels: t1 = {} ms < 1.5 * {} ms", t1,
        n.total));
  }
  return codes;
}

}  // namespace fesctl::devices
