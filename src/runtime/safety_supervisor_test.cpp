#include "fesctl/runtime/safety_supervisor.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

namespace fesctl::runtime {
namespace {

devices::CrankSample sample(double cadence_rpm, std::uint32_t seq, bool valid = true) {
  devices::CrankSample s;
  s.cadence_rpm = cadence_rpm;
  s.angle_rad = 1.0;
  s.sequence = seq;
  s.valid = valid;
  return s;
}

TEST(SafetySupervisor, RunsWithFreshInRangeSamples) {
  SafetySupervisor sup{SafetyLimits{}};
  for (std::uint32_t k = 0; k < 100; ++k) sup.check_sample(sample(50.0, k), 0.05 * k);
  EXPECT_FALSE(sup.stopped());
  EXPECT_EQ(sup.stop_reason(), StopReason::none);
  EXPECT_TRUE(sup.events().empty());
}

TEST(SafetySupervisor, StaleSensorStopsAfterTheTimeout) {
  SafetyLimits lim;
  lim.stale_timeout_s = 0.25;
  SafetySupervisor sup{lim};
  sup.check_sample(sample(50.0, 7), 0.0);
  // The same sequence number again: no fresh sample. 0.25 s old is still acceptable
  // (timeout is "older than"), 0.30 s is not.
  for (double t : {0.05, 0.10, 0.15, 0.20, 0.25}) {
    sup.check_sample(sample(50.0, 7), t);
    EXPECT_FALSE(sup.stopped()) << t;
  }
  sup.check_sample(sample(50.0, 7), 0.30);
  EXPECT_TRUE(sup.stopped());
  EXPECT_EQ(sup.stop_reason(), StopReason::stale_sensor);
  EXPECT_DOUBLE_EQ(sup.stop_time_s(), 0.30);
  EXPECT_NEAR(sup.events()[0].value, 0.30, 1e-12);  // the age of the last sample
}

TEST(SafetySupervisor, InvalidSamplesCountAsStale) {
  SafetySupervisor sup{SafetyLimits{}};
  sup.check_sample(sample(50.0, 1), 0.0);
  for (int k = 1; k <= 5; ++k) sup.check_sample(sample(0.0, 1 + k, false), 0.05 * k);
  EXPECT_FALSE(sup.stopped());
  sup.check_sample(sample(0.0, 9, false), 0.30);
  EXPECT_EQ(sup.stop_reason(), StopReason::stale_sensor);
}

TEST(SafetySupervisor, NaNInASampleStopsAtOnce) {
  for (int field = 0; field < 4; ++field) {
    SafetySupervisor sup{SafetyLimits{}};
    devices::CrankSample s = sample(50.0, 1);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (field == 0) s.angle_rad = nan;
    if (field == 1) s.cadence_rpm = nan;
    if (field == 2) s.torque_Nm = std::numeric_limits<double>::infinity();
    if (field == 3) s.power_W = nan;
    sup.check_sample(s, 0.5);
    EXPECT_EQ(sup.stop_reason(), StopReason::invalid_sample) << field;
  }
}

TEST(SafetySupervisor, OverspeedStopsEvenBeforeArming) {
  SafetySupervisor sup{SafetyLimits{}};
  sup.check_sample(sample(100.5, 1), 0.0);  // max_cadence_rpm = 100
  EXPECT_EQ(sup.stop_reason(), StopReason::cadence_out_of_range);
  EXPECT_DOUBLE_EQ(sup.events()[0].value, 100.5);
}

TEST(SafetySupervisor, StallStopsOnlyOnceTheCrankHasTurned) {
  SafetySupervisor sup{SafetyLimits{}};  // min_cadence_rpm = 5
  sup.check_sample(sample(0.0, 1), 0.0);  // starting from rest: allowed
  sup.check_sample(sample(3.0, 2), 0.05);
  EXPECT_FALSE(sup.stopped());
  sup.check_sample(sample(20.0, 3), 0.10);  // arms the lower bound
  sup.check_sample(sample(4.9, 4), 0.15);
  EXPECT_EQ(sup.stop_reason(), StopReason::cadence_out_of_range);
  EXPECT_DOUBLE_EQ(sup.events()[0].value, 4.9);
}

TEST(SafetySupervisor, SpasmTorqueStopsAtOnceInEitherDirection) {
  for (const double torque_Nm : {40.5, -40.5}) {  // max_torque_Nm = 40
    SafetySupervisor sup{SafetyLimits{}};
    devices::CrankSample s = sample(50.0, 1);
    s.torque_Nm = 40.0;  // at the limit: still allowed
    sup.check_sample(s, 0.0);
    EXPECT_FALSE(sup.stopped());
    s.sequence = 2;
    s.torque_Nm = torque_Nm;
    sup.check_sample(s, 0.05);
    EXPECT_EQ(sup.stop_reason(), StopReason::spasm_torque) << torque_Nm;
    EXPECT_DOUBLE_EQ(sup.events()[0].value, torque_Nm);
  }
}

TEST(SafetySupervisor, OperatorStopAndDeviceFaultsAreRecorded) {
  SafetySupervisor sup{SafetyLimits{}};
  devices::StimulatorStatus st;
  sup.check_devices(st, false, 0.0);
  EXPECT_FALSE(sup.stopped());
  sup.request_stop(StopReason::operator_stop, 1.0);
  st.fault = devices::StimulatorFault::link_lost;
  sup.check_devices(st, true, 1.05);
  ASSERT_EQ(sup.events().size(), 3u);
  EXPECT_EQ(sup.stop_reason(), StopReason::operator_stop);  // the first one latches
  EXPECT_EQ(sup.events()[1].reason, StopReason::stimulator_fault);
  EXPECT_EQ(sup.events()[1].value, static_cast<double>(devices::StimulatorFault::link_lost));
  EXPECT_EQ(sup.events()[2].reason, StopReason::ergometer_fault);
  // a repeated reason is recorded once
  sup.check_devices(st, true, 1.10);
  EXPECT_EQ(sup.events().size(), 3u);
}

TEST(SafetySupervisor, StopIsLatchedAndZeroesEverything) {
  SafetySupervisor sup{SafetyLimits{}};
  EXPECT_DOUBLE_EQ(sup.limit_command(200.0, 0.0), 200.0);
  sup.check_sample(sample(150.0, 1), 0.05);
  ASSERT_TRUE(sup.stopped());
  for (std::uint32_t k = 2; k < 10; ++k) sup.check_sample(sample(50.0, k), 0.05 * k);
  EXPECT_TRUE(sup.stopped());
  EXPECT_DOUBLE_EQ(sup.limit_command(200.0, 0.5), 0.0);
  std::vector<devices::ChannelPulse> pulses(3, devices::ChannelPulse{80.0, 300.0});
  sup.limit_pulses(pulses, 0.5);
  for (const auto& p : pulses) EXPECT_DOUBLE_EQ(p.pulse_width_us, 0.0);
}

TEST(SafetySupervisor, NonFiniteCommandStops) {
  SafetySupervisor sup{SafetyLimits{}};
  EXPECT_DOUBLE_EQ(sup.limit_command(std::nan(""), 2.0), 0.0);
  EXPECT_EQ(sup.stop_reason(), StopReason::non_finite_command);
}

TEST(SafetySupervisor, PulseWidthsAreClampedAndCounted) {
  SafetyLimits lim;
  lim.max_pulse_width_us = 400.0;
  SafetySupervisor sup{lim};
  EXPECT_DOUBLE_EQ(sup.limit_command(500.0, 0.0), 400.0);
  EXPECT_DOUBLE_EQ(sup.limit_command(-20.0, 0.0), 0.0);
  std::vector<devices::ChannelPulse> pulses = {{80.0, 450.0}, {80.0, 100.0}, {80.0, -5.0}};
  sup.limit_pulses(pulses, 0.0);
  EXPECT_DOUBLE_EQ(pulses[0].pulse_width_us, 400.0);
  EXPECT_DOUBLE_EQ(pulses[1].pulse_width_us, 100.0);
  EXPECT_DOUBLE_EQ(pulses[2].pulse_width_us, 0.0);
  EXPECT_EQ(sup.clamp_count(), 2);
  EXPECT_FALSE(sup.stopped());  // saturation is not a fault
}

TEST(SafetySupervisor, CurrentAboveTheLimitStops) {
  SafetySupervisor sup{SafetyLimits{}};  // 120 mA
  std::vector<devices::ChannelPulse> pulses = {{90.0, 100.0}, {121.0, 100.0}};
  sup.limit_pulses(pulses, 3.0);
  EXPECT_EQ(sup.stop_reason(), StopReason::current_limit);
  EXPECT_DOUBLE_EQ(sup.events()[0].value, 121.0);
  EXPECT_DOUBLE_EQ(pulses[0].pulse_width_us, 0.0);
}

TEST(SafetySupervisor, ConfigurationIsCheckedBeforeStimulation) {
  SafetySupervisor sup{SafetyLimits{}};
  devices::ChannelListConfig cfg;
  cfg.active = {true, true};
  const std::vector<double> ok = {90.0, 80.0};
  EXPECT_NO_THROW(sup.check_configuration(cfg, ok));
  const std::vector<double> too_high = {90.0, 130.0};
  try {
    sup.check_configuration(cfg, too_high);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("channel 1 current = 130"), std::string::npos) << e.what();
  }
  cfg.main_period_ms = 10.0;  // 100 Hz > 50 Hz
  try {
    sup.check_configuration(cfg, ok);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("100 Hz"), std::string::npos) << e.what();
  }
  cfg.main_period_ms = 50.0;
  const std::vector<double> one = {90.0};
  EXPECT_THROW(sup.check_configuration(cfg, one), std::invalid_argument);
}

TEST(SafetyLimits, ValidateNamesTheField) {
  SafetyLimits lim;
  lim.max_cadence_rpm = 2.0;
  try {
    lim.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_cadence_rpm = 2"), std::string::npos) << e.what();
  }
  lim = SafetyLimits{};
  lim.max_torque_Nm = 0.0;
  EXPECT_THROW(lim.validate(), std::invalid_argument);
  lim = SafetyLimits{};
  lim.max_pulse_width_us = std::nan("");
  EXPECT_THROW(SafetySupervisor{lim}, std::invalid_argument);
}

TEST(SafetySupervisor, SupervisionAllocatesNothing) {
  SafetySupervisor sup{SafetyLimits{}};
  std::vector<devices::ChannelPulse> pulses(6, devices::ChannelPulse{80.0, 300.0});
  devices::StimulatorStatus st;
  fesctl::testing::AllocationCounter counter;
  for (std::uint32_t k = 0; k < 50; ++k) {
    sup.check_sample(sample(50.0, k), 0.05 * k);
    sup.check_devices(st, false, 0.05 * k);
    (void)sup.limit_command(600.0, 0.05 * k);
    sup.limit_pulses(pulses, 0.05 * k);
  }
  sup.request_stop(StopReason::operator_stop, 3.0);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace fesctl::runtime
