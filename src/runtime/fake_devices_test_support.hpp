#pragma once
// Scriptable devices for the runtime's own tests (not a simulation: no physics).
#include <vector>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/stimulator.hpp"

namespace fesctl::runtime::testing {

class FakeStimulator final : public devices::Stimulator {
 public:
  void start(const devices::ChannelListConfig& config) override {
    ++starts;
    config_ = config;
    status_.running = true;
  }
  void update(std::span<const devices::ChannelPulse> pulses) noexcept override {
    ++status_.updates_sent;
    last_count = pulses.size();
    for (std::size_t i = 0; i < pulses.size() && i < last.size(); ++i) last[i] = pulses[i];
  }
  void stop() noexcept override {
    ++stops;
    status_.running = false;
  }
  devices::StimulatorStatus status() const noexcept override { return status_; }

  devices::StimulatorStatus status_;
  devices::ChannelListConfig config_;
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> last{};
  std::size_t last_count = 0;
  int starts = 0;
  int stops = 0;
};

class FakeErgometer final : public devices::Ergometer {
 public:
  devices::CrankSample read() noexcept override {
    devices::CrankSample s = next;
    if (advance_sequence) s.sequence = ++sequence_;
    else s.sequence = sequence_;
    return s;
  }
  void set_resistance(double level) noexcept override {
    resistance = level;
    ++resistance_sets;
  }
  void set_mode(devices::ErgometerMode) noexcept override {}
  void set_motor_cadence_rpm(double) noexcept override {}
  bool faulted() const noexcept override { return fault; }

  devices::CrankSample next{0.0, 1.0, 50.0, 0.0, 0.0, true, 0};
  bool advance_sequence = true;
  bool fault = false;
  double resistance = -1.0;
  int resistance_sets = 0;

 private:
  std::uint32_t sequence_ = 0;
};

}  // namespace fesctl::runtime::testing
