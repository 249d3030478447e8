#pragma once
// Pieces the kinds' self-tests (rehastim1/, rehastim2/) share: a step timer, the
// one-channel zero-current list, and the zero-current soak.
#include <array>
#include <chrono>
#include <cstddef>
#include <thread>

#include "fesctl/devices/stimulator.hpp"

namespace fesctl::devices::check_steps {

using Clock = std::chrono::steady_clock;

struct StepTimer {
  Clock::time_point t0 = Clock::now();
  double ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
};

inline ChannelListConfig one_channel(int channel) {
  ChannelListConfig c;
  c.active[static_cast<std::size_t>(channel - 1)] = true;
  c.main_period_ms = 50.0;
  c.group_period_ms = 8.0;
  return c;
}

/// Zero-current updates every 50 ms for soak_s; ok turns false when a fault latches.
template <class Stim>
void soak(Stim& stim, double soak_s, bool& ok) {
  const std::array<ChannelPulse, kMaxStimChannels> zero{};
  const Clock::time_point end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(soak_s));
  do {
    stim.update(zero);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (stim.status().fault != StimulatorFault::none) {
      ok = false;
      return;
    }
  } while (Clock::now() < end);
}

}  // namespace fesctl::devices::check_steps
