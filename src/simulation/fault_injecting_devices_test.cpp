#include "fesctl/simulation/fault_injecting_devices.hpp"

#include <array>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

namespace fesctl::simulation {
namespace {

class RecordingStimulator final : public devices::Stimulator {
 public:
  void start(const devices::ChannelListConfig&) override { running = true; }
  void update(std::span<const devices::ChannelPulse> p) noexcept override {
    ++updates;
    last_width_us = p[0].pulse_width_us;
  }
  void stop() noexcept override { ++stops; }
  devices::StimulatorStatus status() const noexcept override { return {}; }
  bool running = false;
  int updates = 0, stops = 0;
  double last_width_us = 0.0;
};

class CountingErgometer final : public devices::Ergometer {
 public:
  devices::CrankSample read() noexcept override {
    devices::CrankSample s;
    s.valid = true;
    s.sequence = ++seq;
    s.cadence_rpm = 50.0;
    s.torque_Nm = 5.0;
    return s;
  }
  void set_resistance(double) noexcept override {}
  void set_mode(devices::ErgometerMode) noexcept override {}
  void set_motor_cadence_rpm(double) noexcept override {}
  bool faulted() const noexcept override { return false; }
  std::uint32_t seq = 0;
};

devices::ChannelPulse pulse(double width_us, double current_mA) {
  devices::ChannelPulse p;
  p.pulse_width_us = width_us;
  p.current_mA = current_mA;
  return p;
}

devices::ChannelListConfig two_channels() {
  devices::ChannelListConfig c;
  c.active[0] = c.active[1] = true;
  return c;
}

// What the witness counts, by hand: 2 active channels per update; a pulse over 500 us or
// 120 mA, negative or NaN is beyond the limits; the inactive channel 2 is not counted.
TEST(FaultInjectingStimulator, WitnessesEveryPulseThatReachesTheDevice) {
  auto inner = std::make_shared<RecordingStimulator>();
  double now = 10.0;
  FaultInjectingStimulator stim(
      inner, [&] { return now; }, PulseLimits{500.0, 120.0});
  stim.start(two_channels());
  EXPECT_DOUBLE_EQ(stim.started_at_s(), 10.0);
  std::array<devices::ChannelPulse, 3> p{};
  p[0] = pulse(300.0, 50.0);
  p[1] = pulse(0.0, 50.0);
  p[2] = pulse(900.0, 130.0);  // inactive: the device ignores it
  now = 10.05;
  stim.update(p);
  p[1] = pulse(500.5, 50.0);
  now = 10.10;
  stim.update(p);
  p[0] = pulse(std::numeric_limits<double>::quiet_NaN(), 50.0);
  p[1] = pulse(100.0, 121.0);
  now = 10.15;
  stim.update(p);
  p[0] = pulse(0.0, 50.0);
  p[1] = pulse(200.0, 0.0);  // no current: does not stimulate
  now = 10.20;
  stim.update(p);
  EXPECT_EQ(stim.pulses_received(), 8);
  EXPECT_EQ(stim.pulses_beyond_limits(), 3);
  EXPECT_DOUBLE_EQ(stim.last_stimulating_update_s(), 10.15);
  EXPECT_EQ(inner->updates, 4);
}

TEST(FaultInjectingStimulator, APulledLinkPassesNothingAndReportsLinkLoss) {
  auto inner = std::make_shared<RecordingStimulator>();
  FaultInjectingStimulator stim(
      inner, [] { return 0.0; }, PulseLimits{});
  stim.start(two_channels());
  std::array<devices::ChannelPulse, 2> p{pulse(300.0, 50.0), pulse(300.0, 50.0)};
  stim.update(p);
  EXPECT_EQ(stim.status().fault, devices::StimulatorFault::none);
  stim.pull_link();
  fesctl::testing::AllocationCounter counter;
  stim.update(p);
  stim.stop();
  const devices::StimulatorStatus s = stim.status();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(s.fault, devices::StimulatorFault::link_lost);
  EXPECT_EQ(inner->updates, 1);
  EXPECT_EQ(inner->stops, 0);
}

TEST(FaultInjectingErgometer, EachSensorFaultChangesTheSamplesFromInjectionOn) {
  auto inner = std::make_shared<CountingErgometer>();
  FaultInjectingErgometer erg(inner);
  const devices::CrankSample before = erg.read();
  EXPECT_EQ(before.sequence, 1u);
  erg.inject(SensorFault::stale);
  EXPECT_EQ(erg.read().sequence, 1u);
  EXPECT_EQ(erg.read().sequence, 1u);
  erg.inject(SensorFault::dropout);
  EXPECT_FALSE(erg.read().valid);
  erg.inject(SensorFault::spasm, 60.0);
  EXPECT_DOUBLE_EQ(erg.read().torque_Nm, 65.0);
  erg.inject(SensorFault::cadence, 120.0);
  EXPECT_DOUBLE_EQ(erg.read().cadence_rpm, 120.0);
  erg.inject(SensorFault::none);
  fesctl::testing::AllocationCounter counter;
  const devices::CrankSample after = erg.read();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(after.valid);
  EXPECT_EQ(after.sequence, 7u);
}

}  // namespace
}  // namespace fesctl::simulation
