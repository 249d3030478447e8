#include "fesctl/simulation/simulated_motorised_ergometer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"

namespace fesctl::simulation {
namespace {

TEST(SimulatedMotorisedErgometer, PhysicalSetPointsReachTheDeviceThroughTheCalibration) {
  plants::MotorisedErgometer device{plants::ErgometerParameters{}};
  SimulatedMotorisedErgometer e(device, devices::ErgometerCalibration{}, true);
  // Hand values (thesis constants): lb_m = floor((-13.37 + 1.37) / -0.12) in {99, 100},
  // ub_m = floor(6.01 / 0.15) = 40, scm = floor(3.135 / 0.3389) = 9,
  // cad_r = floor(40 / 1.1 / 0.75) = 48.
  EXPECT_TRUE(e.set_moment_limits_Nm(-13.37, 6.01));
  EXPECT_NEAR(device.lower_limit_Nm(), -13.37, 0.13);
  EXPECT_DOUBLE_EQ(device.upper_limit_Nm(), 0.15 * 40);
  EXPECT_TRUE(e.set_static_compensation_Nm(3.0));
  EXPECT_DOUBLE_EQ(device.static_compensation_Nm(), 0.3389 * 9 - 0.135);
  e.set_k_omega(1.1);
  e.set_motor_cadence_rpm(40.0);
  EXPECT_DOUBLE_EQ(device.cadence_reference_T_rpm(), 0.75 * 48);
}

TEST(SimulatedMotorisedErgometer, ReadReportsTheDeviceSignalsAndAllocatesNothing) {
  plants::MotorisedErgometer device{plants::ErgometerParameters{}};
  SimulatedMotorisedErgometer e(device, devices::ErgometerCalibration{}, true);
  e.set_moment_limits_Nm(-15.0, 15.0);
  e.set_motor_cadence_rpm(30.0);
  device.advance(5.0);
  fesctl::testing::AllocationCounter counter;
  const devices::CrankSample s = e.read();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(s.valid);
  EXPECT_NEAR(s.cadence_rpm, device.sensed_cadence_rpm(), 0.5);
  EXPECT_NEAR(s.torque_Nm, device.motor_moment_Nm(), 0.5);
  EXPECT_NEAR(std::remainder(s.angle_rad * 180.0 / 3.14159265358979 - device.true_angle_deg(), 360.0), 0.0, 3.0);
  SimulatedMotorisedErgometer no_sensor(device, devices::ErgometerCalibration{}, false);
  EXPECT_TRUE(std::isnan(no_sensor.read().angle_rad));
}

}  // namespace
}  // namespace fesctl::simulation
