#include "fesctl/simulation/virtual_dynamometer.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "fesctl/plants/cyclist_parameters.hpp"
#include "fesctl/plants/leg_dynamics_table.hpp"
#include "fesctl/simulation/simulated_devices.hpp"
#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::simulation {
namespace {

/// S1 without torque noise, so the reading is the model's static torque.
plants::VirtualCyclist quiet_s1() {
  plants::CyclistParameters p = plants::cyclist_preset("S1");
  p.torque_noise_Nm = 0.0;
  return plants::VirtualCyclist(p, 1);
}

struct Isometric {
  double force_N = 0.0, opposing_N = 0.0, held_deg = 0.0;
};

/// Rest 0.5 s, then 1 s of 20 Hz pulses on channel 0 (right quadriceps) at 90 mA / 300 us,
/// the last 0.5 s averaged, minus the rest reading.
Isometric measure_right_quadriceps(double angle_deg) {
  SimulatedWorld world(quiet_s1());
  SimulatedStimulator stimulator(world);
  devices::ChannelListConfig list;
  list.active[0] = true;
  stimulator.start(list);
  VirtualDynamometer gauge(world);
  gauge.hold_at(stim::deg_to_rad(angle_deg));
  double rest = 0.0, force = 0.0, opposing = 0.0, held = 0.0;
  for (int k = 0; k < 10; ++k) rest += gauge.measure_for(0.05).tangential_force_N / 10.0;
  std::vector<stim::ChannelPulse> pulses(6);
  pulses[0] = {90.0, 300.0};
  for (int k = 0; k < 20; ++k) {
    stimulator.update(pulses);
    const devices::DynamometerReading r = gauge.measure_for(0.05);
    if (k >= 10) {
      force += r.tangential_force_N / 10.0;
      opposing += r.opposing_force_N / 10.0;
      held += stim::rad_to_deg(r.held_angle_rad) / 10.0;
    }
  }
  return {force - rest, opposing, held};
}

// Golden values (scipy, /usr/bin/python3): the static crank torque of the right quadriceps
// T r (dk + c dh) / l_c with S1's T = 24 N m, c = 0.3, recruitment
// r = (90 * 300 - 11000) / (40000 - 11000) = 0.551724, and dk, dh the central differences
// (h = 1e-6) of thesis (4.1) and (4.3) for S1's geometry (0.45, 0.50, 0.10, 0.82, 2 deg):
//   90 deg: dk = 0.427511, dh = -0.247202 -> F = 46.7885 N, opposing 0.3 T r |dh| / l_c = 9.8199 N
//   60 deg: dk = 0.342143, dh = -0.137423 -> F = 39.8454 N, opposing 5.4590 N
// The fitness falls by < 0.2 % over the 1.5 s (T_fat = 250 s): tolerance 1 %.
TEST(VirtualDynamometer, ReadsTheStaticTorqueOfOneMuscle) {
  const Isometric at90 = measure_right_quadriceps(90.0);
  EXPECT_NEAR(at90.force_N, 46.7885, 0.01 * 46.7885);
  EXPECT_NEAR(at90.opposing_N, 9.8199, 0.01 * 9.8199);
  EXPECT_NEAR(at90.held_deg, 90.0, 0.2);  // 20000 N m/rad: 5 N m deflect by 0.014 deg
  const Isometric at60 = measure_right_quadriceps(60.0);
  EXPECT_NEAR(at60.force_N, 39.8454, 0.01 * 39.8454);
  EXPECT_NEAR(at60.opposing_N, 5.4590, 0.01 * 5.4590);
}

TEST(VirtualDynamometer, RestReadingIsTheLegsGravityAndMeasuringAllocatesNothing) {
  SimulatedWorld world(quiet_s1());
  VirtualDynamometer gauge(world);
  gauge.hold_at(stim::deg_to_rad(45.0));
  (void)gauge.measure_for(0.2);  // settle
  fesctl::testing::AllocationCounter counter;
  const devices::DynamometerReading r = gauge.measure_for(0.5);
  EXPECT_EQ(counter.count(), 0u);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.opposing_force_N, 0.0, 1e-12);  // nothing stimulated
  // Second method: at rest the clamp holds the legs' gravity, tau = dV/dphi of the leg
  // table (no friction at zero speed, no noise), so F = -dV/dphi / l_c.
  const plants::LegDynamicsTable table(world.cyclist().parameters());
  const double expected_N =
      -table.at(r.held_angle_rad).dpotential_Nm / world.cyclist().parameters().geometry.crank_m;
  EXPECT_GT(std::abs(expected_N), 1.0);
  EXPECT_NEAR(r.tangential_force_N, expected_N, 0.01 * std::abs(expected_N));
}

TEST(VirtualDynamometer, MeasuresNothingWhenNotHolding) {
  SimulatedWorld world(quiet_s1());
  VirtualDynamometer gauge(world);
  EXPECT_FALSE(gauge.measure_for(0.05).valid);
  EXPECT_THROW(gauge.hold_at(std::nan("")), std::runtime_error);
}

}  // namespace
}  // namespace fesctl::simulation
