#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "fesctl/simulation/simulated_devices.hpp"
#include "fesctl/simulation/simulated_world.hpp"

namespace fesctl::simulation {
namespace {

devices::ChannelListConfig six_channels() {
  devices::ChannelListConfig c;
  for (int ch = 0; ch < 6; ++ch) c.active[ch] = true;
  c.main_period_ms = 50.0;
  return c;
}

/// Pulses at `w_us` on the channels whose static interval contains the angle (a crude
/// pattern: quadriceps 55-155 / 235-335 degrees, thesis Table 6.1), current 90 mA.
std::vector<devices::ChannelPulse> quadriceps_pulses(double angle_rad, double w_us) {
  std::vector<devices::ChannelPulse> p(6);
  const double deg = angle_rad * 180.0 / M_PI;
  if (deg >= 55 && deg < 155) p[0] = {90.0, w_us};
  if (deg >= 235 && deg < 335) p[1] = {90.0, w_us};
  return p;
}

/// Mean cadence over the last 10 s of a 30 s ride at pulse width w (0 = no stimulation).
double ride(double w_us, std::uint64_t seed) {
  SimulatedWorld world(plants::VirtualCyclist::preset("S1", seed));
  world.cyclist().set_resistance(world.cyclist().parameters().nominal_resistance_Nms);
  world.cyclist().start(0.0, 50.0);
  SimulatedStimulator stim(world);
  SimulatedErgometer erg(world);
  stim.start(six_channels());
  double sum = 0.0;
  int n = 0;
  for (int k = 1; k <= 600; ++k) {
    const devices::CrankSample s = erg.read();
    stim.update(quadriceps_pulses(s.angle_rad, w_us));
    world.advance_to(0.05 * k);
    if (k > 400) {
      sum += erg.read().cadence_rpm;
      ++n;
    }
  }
  return sum / n;
}

TEST(SimulatedWorld, StimulationDrivesTheCrankAndNoStimulationLetsItStop) {
  const double coasting = ride(0.0, 1);
  const double driven = ride(400.0, 1);
  EXPECT_LT(coasting, 5.0);   // friction and brake stop an unstimulated rider
  EXPECT_GT(driven, 20.0);    // the quadriceps alone keep it turning
  EXPECT_EQ(ride(400.0, 1), driven);  // same seed, same ride
}

TEST(SimulatedWorld, PulsesFireOnceAndTimeMovesOnlyForward) {
  SimulatedWorld world(plants::VirtualCyclist::preset("S1", 1));
  const std::vector<devices::ChannelPulse> p = {{90.0, 300.0}};
  world.set_pulses(p);
  EXPECT_DOUBLE_EQ(world.pending_pulse(0).pulse_width_us, 300.0);
  const std::uint32_t seq = world.sample_sequence();
  world.advance_to(0.05);
  EXPECT_DOUBLE_EQ(world.pending_pulse(0).pulse_width_us, 0.0);
  EXPECT_EQ(world.sample_sequence(), seq + 1);
  EXPECT_NEAR(world.time_s(), 0.05, 1e-9);
  world.advance_to(0.01);  // the past: nothing happens
  EXPECT_EQ(world.sample_sequence(), seq + 1);
  EXPECT_DOUBLE_EQ(world.cyclist().max_received_pulse_width_us(0), 300.0);
}

TEST(SimulatedStimulator, MasksInactiveChannelsAndRefusesOutOfRangePulses) {
  SimulatedWorld world(plants::VirtualCyclist::preset("S1", 1));
  SimulatedStimulator stim(world);
  devices::ChannelListConfig cfg;
  EXPECT_THROW(stim.start(cfg), std::runtime_error);  // no active channel
  cfg.active[1] = true;
  cfg.main_period_ms = 2.0;
  EXPECT_THROW(stim.start(cfg), std::runtime_error);
  cfg.main_period_ms = 50.0;
  stim.start(cfg);
  EXPECT_TRUE(stim.status().running);
  const std::vector<devices::ChannelPulse> p = {{90.0, 300.0}, {80.0, 200.0}};
  stim.update(p);
  EXPECT_DOUBLE_EQ(world.pending_pulse(0).pulse_width_us, 0.0);  // channel 0 is inactive
  EXPECT_DOUBLE_EQ(world.pending_pulse(1).pulse_width_us, 200.0);
  EXPECT_EQ(stim.status().updates_sent, 1u);
  const std::vector<devices::ChannelPulse> too_long = {{0.0, 0.0}, {80.0, 900.0}};
  stim.update(too_long);
  EXPECT_EQ(stim.status().fault, devices::StimulatorFault::limit_violation);
  EXPECT_FALSE(stim.status().running);
  EXPECT_DOUBLE_EQ(world.pending_pulse(1).pulse_width_us, 0.0);  // withdrawn
  stim.update(p);  // refused while stopped
  EXPECT_EQ(stim.status().updates_sent, 1u);
  EXPECT_GE(stim.status().errors, 2u);
  stim.start(cfg);  // a restart clears the latched fault
  EXPECT_EQ(stim.status().fault, devices::StimulatorFault::none);
  stim.inject_fault(devices::StimulatorFault::link_lost);
  EXPECT_EQ(stim.status().fault, devices::StimulatorFault::link_lost);
  EXPECT_FALSE(stim.status().running);
}

TEST(SimulatedErgometer, ReportsTheCyclistAndItsInjectedFaults) {
  SimulatedWorld world(plants::VirtualCyclist::preset("S1", 1));
  world.cyclist().start(1.0, 50.0);
  SimulatedErgometer erg(world);
  world.advance_to(0.05);
  devices::CrankSample s = erg.read();
  EXPECT_TRUE(s.valid);
  EXPECT_NEAR(s.cadence_rpm, world.cyclist().cadence_rpm(), 1e-12);
  EXPECT_NEAR(s.t_s, 0.05, 1e-9);
  EXPECT_GE(s.angle_rad, 0.0);
  EXPECT_LT(s.angle_rad, 2 * M_PI);
  erg.set_resistance(0.8);
  EXPECT_DOUBLE_EQ(world.cyclist().resistance(), 0.8);
  erg.freeze_sensor(true);
  world.advance_to(0.10);
  EXPECT_EQ(erg.read().sequence, s.sequence);  // stale
  erg.freeze_sensor(false);
  EXPECT_NE(erg.read().sequence, s.sequence);
  erg.inject_nan(true);
  EXPECT_TRUE(std::isnan(erg.read().cadence_rpm));
  EXPECT_FALSE(erg.faulted());
  erg.set_resistance(-1.0);
  EXPECT_TRUE(erg.faulted());
  SimulatedErgometer erg2(world);
  erg2.set_mode(devices::ErgometerMode::passive);  // no motor in the simulation
  EXPECT_TRUE(erg2.faulted());
  SimulatedIntensityDial dial(1.7);
  EXPECT_DOUBLE_EQ(dial.intensity(), 1.0);
  dial.set(std::nan(""));
  EXPECT_DOUBLE_EQ(dial.intensity(), 0.0);
}

TEST(SimulatedDevices, TheRealTimePathAllocatesNothing) {
  SimulatedWorld world(plants::VirtualCyclist::preset("S1", 1));
  world.cyclist().start(0.0, 50.0);
  SimulatedStimulator stim(world);
  SimulatedErgometer erg(world);
  stim.start(six_channels());
  std::vector<devices::ChannelPulse> p(6, devices::ChannelPulse{90.0, 250.0});
  fesctl::testing::AllocationCounter counter;
  for (int k = 1; k <= 100; ++k) {
    (void)erg.read();
    stim.update(p);
    erg.set_resistance(0.4);
    world.advance_to(0.05 * k);
  }
  stim.stop();
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace fesctl::simulation
