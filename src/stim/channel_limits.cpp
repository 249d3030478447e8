#include "fesctl/stim/channel_limits.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::stim {
namespace {

void require_positive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("ChannelLimits.") + field +
                                " must be finite and > 0, got " + std::to_string(value));
  }
}

double clamp_value(double value, double max_value) noexcept {
  if (!(value > 0.0)) return 0.0;  // NaN, negative and zero
  return std::min(value, max_value);
}

}  // namespace

void ChannelLimits::validate() const {
  require_positive("max_current_mA", max_current_mA);
  require_positive("max_pulse_width_us", max_pulse_width_us);
  require_positive("max_frequency_Hz", max_frequency_Hz);
}

ChannelPulse clamp_pulse(const ChannelPulse& pulse, const ChannelLimits& limits) noexcept {
  ChannelPulse out = pulse;
  out.current_mA = clamp_value(pulse.current_mA, limits.max_current_mA);
  out.pulse_width_us = clamp_value(pulse.pulse_width_us, limits.max_pulse_width_us);
  return out;
}

bool within_limits(const ChannelPulse& pulse, const ChannelLimits& limits) noexcept {
  return std::isfinite(pulse.current_mA) && std::isfinite(pulse.pulse_width_us) &&
         pulse.current_mA >= 0.0 && pulse.pulse_width_us >= 0.0 &&
         pulse.current_mA <= limits.max_current_mA &&
         pulse.pulse_width_us <= limits.max_pulse_width_us;
}

}  // namespace fesctl::stim
