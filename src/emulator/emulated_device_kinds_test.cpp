// The emulated kinds of `--devices` end to end: the registry parses and opens them like
// hardware specs, the real drivers talk to the in-process emulators, and `devices check`
// passes on them without delivering current.
#include "fesctl/emulator/emulated_device_kinds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fesctl/devices/device_check.hpp"
#include "fesctl/devices/device_spec.hpp"
#include "fesctl/emulator/wait_for_test_support.hpp"

namespace fesctl::emulator {
namespace {

using namespace std::chrono_literals;
using test_support::wait_for;

struct RegisterEmulatedKinds {
  RegisterEmulatedKinds() { add_emulated_device_kinds(devices::device_registry()); }
};

TEST(EmulatedDeviceKinds, RegisteredOnceAndParsed) {
  RegisterEmulatedKinds once;
  add_emulated_device_kinds(devices::device_registry());  // a second call adds nothing
  for (const char* name : {"emulated-rehastim2", "emulated-rehastim1"}) {
    const auto k = devices::device_registry().find(name);
    ASSERT_NE(k, nullptr) << name;
    const devices::DeviceSpec s = devices::parse_device_spec(k->example);
    EXPECT_EQ(s.kind, name);
    EXPECT_TRUE(s.has_stimulator() && s.has_crank() && !s.built_by_caller());
    EXPECT_EQ(to_string(devices::parse_device_spec(to_string(s))), to_string(s));
  }
  EXPECT_EQ(to_string(devices::parse_device_spec("emulated-rehastim2,rider=simple,seed=1")), "emulated-rehastim2");
  EXPECT_THROW(devices::parse_device_spec("emulated-rehastim2,rider=S9"), std::invalid_argument);
  EXPECT_THROW(devices::parse_device_spec("emulated-rehastim2,seed=1.5"), std::invalid_argument);
  EXPECT_THROW(devices::parse_device_spec("emulated-rehastim2+motomed:/dev/x"), std::invalid_argument);
}

TEST(EmulatedDeviceKinds, OpenedLikeHardwareTheMotomedTurnsTheCrank) {
  RegisterEmulatedKinds once;
  for (const char* spec : {"emulated-rehastim2", "emulated-rehastim1"}) {
    std::shared_ptr<devices::Ergometer> ergometer;
    {
      devices::HardwareDevices hw = devices::open_devices(devices::parse_device_spec(spec));
      ASSERT_TRUE(hw.stimulator && hw.ergometer && hw.rehastim2) << spec;
      ASSERT_TRUE(hw.rehastim2->wait_connected(3000ms)) << spec;
      ergometer = hw.ergometer;
    }  // the caller keeps only the interface: the emulators live on with it
    ergometer->set_motor_cadence_rpm(30.0);
    ergometer->set_mode(devices::ErgometerMode::passive);
    EXPECT_TRUE(wait_for([&] {
      const devices::CrankSample s = ergometer->read();
      return s.valid && std::abs(s.cadence_rpm - 30.0) <= 1.0;
    })) << spec << ": " << ergometer->read().cadence_rpm;
    EXPECT_FALSE(ergometer->faulted()) << spec;
  }
}

TEST(EmulatedDeviceKinds, DevicesCheckPassesOnEveryEmulatedKind) {
  RegisterEmulatedKinds once;
  for (const char* spec : {"emulated-rehastim2", "emulated-rehastim1"}) {
    const auto reports = devices::run_device_check(devices::parse_device_spec(spec), devices::DeviceCheckSettings{});
    ASSERT_EQ(reports.size(), 1u);
    for (const auto& s : reports[0].steps) EXPECT_TRUE(s.ok) << spec << ": " << s.name << ": " << s.detail;
    EXPECT_TRUE(reports[0].passed) << spec;
    EXPECT_EQ(reports[0].part, spec);
  }
}

}  // namespace
}  // namespace fesctl::emulator
