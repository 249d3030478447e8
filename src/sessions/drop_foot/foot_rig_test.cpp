// The drop-foot rig: the ILC stride command's tick schedule, and runs of the runtime loop on
// the simulated foot devices compared with the virtual foot stepped by hand.
#include "fesctl/sessions/drop_foot/foot_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "fesctl/sessions/drop_foot/foot_commands.hpp"
#include "fesctl/sessions/drop_foot/simulated_foot_devices.hpp"

namespace fesctl::sessions {
namespace {

runtime::CommandInputs pitch(double y) {
  runtime::CommandInputs in;
  in.angle_rad = y;
  return in;
}

// Schedule worked out by hand from the contract in foot_commands.hpp: stance 2, phi 1,
// n_bar 3 -> the window starts at tick 1, the swing at tick 2; y(1) = 0.6 >= c = 0.5,
// y(2) = 0.4 < 0.5 ends the swing, so stimulation is off from tick 4 and y(3) is not kept.
TEST(IlcStrideCommand, FollowsThePhaseLeadWindowAndStopsAtToeContact) {
  IlcStrideCommand command({0.5, 0.5, 0.5}, 256.0);
  const std::vector<double> profile = {0.125, 0.25, 0.5};
  command.prepare(profile, 2, 1);
  EXPECT_EQ(command.periods(), 5);
  fesctl::testing::AllocationCounter counter;
  EXPECT_EQ(command.pulse_width_us(pitch(0.0)), 0.0);     // k = 0: stance
  EXPECT_EQ(command.pulse_width_us(pitch(0.0)), 32.0);    // k = 1: u(1 - phi) = 0.125
  EXPECT_EQ(command.pulse_width_us(pitch(0.0)), 64.0);    // k = 2: swing starts, 0.25
  EXPECT_EQ(command.pulse_width_us(pitch(0.6)), 128.0);   // k = 3: y(1) kept, 0.5
  EXPECT_EQ(command.pulse_width_us(pitch(0.4)), 0.0);     // k = 4: y(2) below c: off
  EXPECT_EQ(command.pulse_width_us(pitch(0.9)), 0.0);     // k = 5: the loop's last tick
  EXPECT_EQ(counter.count_this_thread(), 0u);
  ASSERT_EQ(command.measured().size(), 2u);
  EXPECT_EQ(command.measured()[0], 0.6);
  EXPECT_EQ(command.measured()[1], 0.4);
}

// Without contact the last profile value is held to the end of the swing (window of n_bar
// samples ends phi samples early) and all n_bar samples are kept.
TEST(IlcStrideCommand, HoldsTheLastValueWithoutContact) {
  IlcStrideCommand command({0.0, 0.0}, 256.0);
  const std::vector<double> profile = {0.25, 0.5};
  command.prepare(profile, 1, 1);
  const std::vector<double> expected = {64.0, 128.0, 128.0, 0.0};
  for (double w : expected) EXPECT_EQ(command.pulse_width_us(pitch(0.1)), w);
  EXPECT_EQ(command.measured().size(), 2u);
}

struct FootBench {
  explicit FootBench(const plants::FootParameters& p)
      : world(p), stimulator(world), sensor(world), clock(world), rig(stimulator, sensor, clock, settings(p)) {}
  static FootRigSettings settings(const plants::FootParameters& p) {
    FootRigSettings s;
    s.Ts_s = p.Ts_s;
    s.safety.max_pulse_width_us = kFootFullScalePulseWidthUs;
    return s;
  }
  SimulatedFootWorld world;
  SimulatedFootStimulator stimulator;
  SimulatedFootPitchSensor sensor;
  FootWorldClock clock;
  FootRig rig;
};

// Second method: the same foot (same seed) stepped directly with the sequence. The loop
// adds no delay: the sample read at tick k + 1 is the foot's output of period k. 1.5 is
// clamped by the supervisor to the full scale, which the foot clips to as well.
TEST(FootRig, LoopRunEqualsTheFootSteppedByHand) {
  plants::FootParameters p;
  p.seed = 3;
  plants::VirtualFoot by_hand(p);
  FootBench bench(p);
  by_hand.begin_stride();
  bench.world.begin_stride();
  const std::vector<double> u = {0.0, 0.3, 0.7, 1.5, 0.2, 0.0, 0.5};
  RecordedSequenceCommand command(u.size(), kFootFullScalePulseWidthUs);
  for (int pass = 0; pass < 2; ++pass) {  // two consecutive runs continue the same foot
    command.prepare(u);
    const runtime::LoopResult r = bench.rig.run_stride(command, command.periods(), nullptr);
    EXPECT_TRUE(r.completed());
    EXPECT_EQ(r.ticks, static_cast<std::int64_t>(u.size()) + 1);
    EXPECT_EQ(r.clamp_count, 1);
    ASSERT_EQ(command.measured().size(), u.size());
    for (std::size_t k = 0; k < u.size(); ++k) {
      EXPECT_EQ(command.measured()[k], by_hand.step(u[k])) << "pass " << pass << " period " << k;
      EXPECT_EQ(command.applied_u()[k], u[k]);
    }
  }
  EXPECT_EQ(bench.world.steps(), 2 * static_cast<long>(u.size()));
  EXPECT_EQ(bench.world.foot().fatigue(), by_hand.fatigue());
}

// The supervisor's stop path: a NaN in the profile stops the stride (non-finite command),
// stimulation goes to zero and the rig reports the reason.
TEST(FootRig, SupervisorStopEndsTheStrideWithItsReason) {
  FootBench bench(plants::FootParameters{});
  const std::vector<double> u = {0.2, std::numeric_limits<double>::quiet_NaN(), 0.2};
  RecordedSequenceCommand command(u.size(), kFootFullScalePulseWidthUs);
  command.prepare(u);
  try {
    bench.rig.run_stride(command, command.periods(), nullptr);
    FAIL() << "expected a stop";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("non"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(bench.stimulator.status().running);
}

}  // namespace
}  // namespace fesctl::sessions
