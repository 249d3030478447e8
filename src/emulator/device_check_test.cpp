// `fesctl devices check` (devices::run_device_check) against the emulated devices over a pty.
#include <gtest/gtest.h>

#include <stdexcept>

#include "fesctl/devices/device_check.hpp"
#include "fesctl/emulator/emulator_runner.hpp"

namespace fesctl::emulator {
namespace {

TEST(DeviceCheck, Sm2PassesAgainstTheEmulatorWithoutDeliveringCurrent) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::DeviceCheckOptions o;
  o.port = emu.port();
  o.protocol = 2;
  o.idle_s = 0.5;
  const devices::DeviceCheckReport r = devices::run_device_check(o);
  for (const auto& s : r.steps) EXPECT_TRUE(s.ok) << s.name << ": " << s.detail;
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.protocol_version, 1);
  EXPECT_GE(r.updates_sent, 1u);
  EXPECT_EQ(r.decoder.errors(), 0u);
  const auto st = emu.with_device([](Rehastim2Device& d, double) { return d.stats(); });
  EXPECT_GE(st.list_passes, 1u);
  EXPECT_LT(st.last_pulse_t_s, 0.0);  // no pass ever carried current
  EXPECT_EQ(st.errors_answered, 0u);
}

TEST(DeviceCheck, Sm1PassesAgainstTheEmulator) {
  Rehastim1Emulator emu("", Rehastim1Device{});
  devices::DeviceCheckOptions o;
  o.port = emu.port();
  o.protocol = 1;
  const devices::DeviceCheckReport r = devices::run_device_check(o);
  for (const auto& s : r.steps) EXPECT_TRUE(s.ok) << s.name << ": " << s.detail;
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.nacks, 0u);
  EXPECT_LT(emu.with_device([](Rehastim1Device& d, double) { return d.stats().last_pulse_t_s; }),
            0.0);
}

TEST(DeviceCheck, WrongProtocolOrMissingPortFailsWithAReason) {
  Rehastim1Emulator emu("", Rehastim1Device{});  // an SM1 device never sends Init
  devices::DeviceCheckOptions o;
  o.port = emu.port();
  o.protocol = 2;
  const devices::DeviceCheckReport r = devices::run_device_check(o);
  EXPECT_FALSE(r.passed);
  ASSERT_GE(r.steps.size(), 2u);
  EXPECT_NE(r.steps[1].detail.find("no Init"), std::string::npos);
  o.port = "/nonexistent/tty";
  const devices::DeviceCheckReport r2 = devices::run_device_check(o);
  EXPECT_FALSE(r2.passed);
  EXPECT_NE(r2.steps.at(0).detail.find("/nonexistent/tty"), std::string::npos);
  o.protocol = 3;
  EXPECT_THROW(devices::run_device_check(o), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::emulator
