#pragma once
// Per-channel stimulation limits. Every pulse that leaves the pattern passes through
// clamp_pulse(), so no code path can apply more current or pulse width than configured,
// and the pattern never pulses a channel more often than max_frequency_Hz (checked when
// the pattern is built, enforced per pulse).
//
// Defaults follow the trike stimulator of Schauer thesis §4.4.2 (currents up to 120 mA) and
// the pulse-width range of the RehaStim (thesis Table 5.5: 0, 20 ... 500 us); the trike
// itself allowed up to 800 us (seed 000 §2.1), which a subject file may set.
#include "fesctl/devices/stimulator.hpp"

namespace fesctl::stim {

using devices::ChannelPulse;

struct ChannelLimits {
  double max_current_mA = 120.0;
  double max_pulse_width_us = 500.0;
  double max_frequency_Hz = 50.0;
  /// Throws std::invalid_argument naming the field and value (must be finite, > 0).
  void validate() const;
};

/// The pulse with NaN or negative current / pulse width replaced by 0 and both limited to
/// the channel's maxima. The mode is kept.
ChannelPulse clamp_pulse(const ChannelPulse& pulse, const ChannelLimits& limits) noexcept;

/// True when the pulse respects the limits (finite, non-negative, within the maxima).
bool within_limits(const ChannelPulse& pulse, const ChannelLimits& limits) noexcept;

}  // namespace fesctl::stim
