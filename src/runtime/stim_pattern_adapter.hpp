#pragma once
// The loop's PulsePattern realised by the crank-angle stimulation pattern of stim/
// (thesis (4.4), seed 000 §2.2-2.3): decisions from the sampled angle and cadence, with
// the latency rotation and the channel limits of the pattern. Allocation-free.
#include <array>

#include "fesctl/runtime/loop_interfaces.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::runtime {

class StimPatternAdapter final : public PulsePattern {
 public:
  explicit StimPatternAdapter(stim::StimulationPattern& pattern) : pattern_(pattern) {}
  void decide(double angle_rad, double cadence_rpm, double pulse_width_us,
              std::span<devices::ChannelPulse> pulses) noexcept override {
    pattern_.decide(angle_rad, cadence_rpm, pulse_width_us, all_);
    for (std::size_t ch = 0; ch < pulses.size() && ch < all_.size(); ++ch) pulses[ch] = all_[ch];
  }

 private:
  stim::StimulationPattern& pattern_;
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> all_{};
};

}  // namespace fesctl::runtime
