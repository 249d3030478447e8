#include "fesctl/sessions/common/stimulation_request.hpp"

#include <array>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::sessions {

void StimulationRequest::add_pattern(const stim::PatternSettings& pattern, const std::string& prefix) {
  using Q = devices::StimulationLimit::Quantity;
  for (std::size_t i = 0; i < pattern.channels.size(); ++i) {
    const stim::ChannelSettings& c = pattern.channels[i];
    const std::string key = fmt::format("{}channel[{}].", prefix, i);
    limits.push_back({key + "current_mA", c.current_mA, Q::current_mA});
    limits.push_back({key + "max_current_mA", c.limits.max_current_mA, Q::current_mA});
    limits.push_back({key + "max_pulse_width_us", c.limits.max_pulse_width_us, Q::pulse_width_us});
    limits.push_back({key + "max_frequency_Hz", c.limits.max_frequency_Hz, Q::frequency_Hz});
  }
  limits.push_back(
      {prefix + "channel (entries)", static_cast<double>(pattern.channels.size()), Q::channel_count});
}

void StimulationRequest::check_against(const devices::DeviceSpec& spec) const {
  using Q = devices::StimulationLimit::Quantity;
  constexpr std::array<std::pair<Q, const char*>, 4> kStated{{{Q::current_mA, "current"},
                                                              {Q::pulse_width_us, "pulse width"},
                                                              {Q::frequency_Hz, "frequency"},
                                                              {Q::channel_count, "channel count"}}};
  for (const auto& [quantity, name] : kStated) {
    bool stated = false;
    for (const devices::StimulationLimit& l : limits) stated = stated || l.quantity == quantity;
    if (!stated) {
      throw std::logic_error(fmt::format(
          "the session states no {} limit for its stimulator (StimulationRequest): every session that opens "
          "a stimulator states its current, pulse width, frequency and channel count",
          name));
    }
  }
  spec.check_stimulation_limits(limits);
  if (channel_list) spec.check_channel_list(*channel_list);
}

}  // namespace fesctl::sessions
