#pragma once
// What a session will ask of its stimulator, stated before any port is opened: every limit
// of its session, subject and pattern files by key (current, pulse width, frequency,
// channel count) and the channel list it will start ((5.30)-(5.31)). open_hardware_devices()
// (session_devices.hpp) takes one and checks it against the selected device's limits
// (devices::StimulatorRange) before it opens a port; a session cannot open hardware
// without stating it, and one that states no current, pulse width, frequency or channel
// count is an internal error. So every session with a stimulator gets the check.
#include <optional>
#include <string>
#include <vector>

#include "fesctl/devices/device_spec.hpp"
#include "fesctl/stim/pulse.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::sessions {

struct StimulationRequest {
  std::vector<devices::StimulationLimit> limits;
  std::optional<stim::ChannelListConfig> channel_list;  ///< checked by the device kind, if it can

  /// Adds what a pattern asks for, each named "<prefix>channel[i].<key>" (prefix e.g.
  /// "pattern." for a subject's pattern): every channel's current_mA, max_current_mA,
  /// max_pulse_width_us and max_frequency_Hz, and the number of channels.
  void add_pattern(const stim::PatternSettings& pattern, const std::string& prefix);

  /// Throws std::invalid_argument "<key> = <value> <unit> is outside the <device>'s range ..."
  /// for the first limit or channel list the device of `spec` cannot deliver; throws
  /// std::logic_error when the request states no current, pulse width, frequency or
  /// channel count (a session that forgot to state its limits).
  void check_against(const devices::DeviceSpec& spec) const;
};

}  // namespace fesctl::sessions
