#pragma once
// The stimulator interface that the runtime loop drives. Implemented by the simulated
// stimulator (virtual patient) and by the ScienceMode 1/2 drivers; the loop code is the
// same for both (architecture.md).
//
// Real-time contract: update() and stop() allocate nothing and throw nothing; a device
// problem is latched in status() and stops stimulation.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "fesctl/stim/pulse.hpp"

namespace fesctl::devices {

// The pulse vocabulary (stim/pulse.hpp), under the names the device code has always used.
using stim::ChannelListConfig;
using stim::ChannelPulse;
using stim::kMaxStimChannels;
using stim::PulseMode;

/// Latched state; any fault means "stimulation is off until restarted".
enum class StimulatorFault : std::uint8_t {
  none = 0,
  link_lost,        ///< no answer / port vanished / watchdog expired
  device_error,     ///< the device reported an error (electrode, range, mode)
  limit_violation,  ///< a request exceeded the configured channel limits
  protocol_error,   ///< malformed / unexpected answers beyond the tolerated count
};
std::string_view to_string(StimulatorFault fault) noexcept;

struct StimulatorStatus {
  bool running = false;
  StimulatorFault fault = StimulatorFault::none;
  std::uint32_t updates_sent = 0;
  std::uint32_t errors = 0;
  /// Why the fault was latched, as text (NUL-terminated; empty when fault == none).
  std::array<char, 128> fault_detail{};
  std::string_view detail() const noexcept { return std::string_view(fault_detail.data()); }
};

class Stimulator {
 public:
  virtual ~Stimulator() = default;
  /// Initialises the channel list; may block for the device handshake; throws
  /// std::runtime_error when the device refuses (before any stimulation).
  virtual void start(const ChannelListConfig& config) = 0;
  /// New pulses for every channel (index = channel); inactive channels are ignored.
  virtual void update(std::span<const ChannelPulse> pulses) noexcept = 0;
  /// Stops all stimulation now. Safe to call at any time, repeatedly.
  virtual void stop() noexcept = 0;
  virtual StimulatorStatus status() const noexcept = 0;
  /// Mean time from update() to the pulses leaving the device, for a list started with
  /// `config`: the link's share of the delay from decision to pulse, which the pattern's
  /// latency compensation (thesis (4.4)) must add to the muscles' own. 0 for a device that
  /// delivers at once (the simulated one).
  virtual double delivery_latency_s(const ChannelListConfig& config) const noexcept {
    (void)config;
    return 0.0;
  }
};

}  // namespace fesctl::devices
