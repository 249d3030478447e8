// `--devices rehastim1:A+motomed:B` end to end through the drivers (devices::open_devices)
// and the two emulated devices sharing one crank: the RehaStim stimulates, the MOTOmed of
// the RehaStim2 link reports the crank and runs its motor, the RehaStim2's stimulator is
// never started, and a pulled MOTOmed link shows up as an ergometer fault.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <chrono>
#include <memory>
#include <thread>

#include "fesctl/devices/device_spec.hpp"
#include "fesctl/emulator/emulator_runner.hpp"
#include "fesctl/emulator/shared_crank_model.hpp"
#include "fesctl/emulator/wait_for_test_support.hpp"

namespace fesctl::emulator {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

using test_support::wait_for;

TEST(CompositeDevices, RehaStimStimulatesAndTheMotomedLinkReportsTheSharedCrank) {
  const auto crank = std::make_shared<SharedCrankModel>(make_crank_model("simple"));
  Rehastim2DeviceOptions o;
  o.motomed = true;
  o.crank_model = crank;
  const auto epoch = Clock::now();
  Rehastim1Emulator sm1_emu("", Rehastim1Device{crank}, epoch);
  Rehastim2Emulator sm2_emu("", Rehastim2Device{o}, epoch);
  devices::HardwareDevices hw =
      devices::open_devices(devices::parse_device_spec("rehastim1:" + sm1_emu.port() + "+motomed:" + sm2_emu.port()));
  ASSERT_TRUE(hw.stimulator && hw.ergometer && hw.rehastim2);
  ASSERT_TRUE(hw.rehastim2->wait_connected(3000ms));

  // the MOTOmed's motor turns the crank (passive, 30 rpm) and the link reports it
  hw.ergometer->set_motor_cadence_rpm(30.0);
  hw.ergometer->set_mode(devices::ErgometerMode::passive);
  ASSERT_TRUE(wait_for([&] {
    const devices::CrankSample s = hw.ergometer->read();
    return s.valid && std::abs(s.cadence_rpm - 30.0) <= 1.0;
  })) << hw.ergometer->read().cadence_rpm;

  // the RehaStim's pulses reach the crank the MOTOmed device holds
  devices::ChannelListConfig c;
  c.active[0] = c.active[1] = true;
  c.main_period_ms = 50.0;
  c.group_period_ms = 3.0;  // (5.30) 3 >= 1.5 * 2
  hw.stimulator->start(c);
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> p{};
  p[0] = p[1] = {30.0, 200.0, devices::PulseMode::single};
  hw.stimulator->update(p);
  ASSERT_TRUE(wait_for([&] {
    return sm2_emu.with_device([](Rehastim2Device& d, double) { return d.crank().total_charge_uC(); }) > 100.0;
  }));
  EXPECT_TRUE(hw.stimulator->status().running);
  sm2_emu.with_device([](Rehastim2Device& d, double) {
    EXPECT_EQ(d.mode(), devices::sm2::StimulationMode::start);  // its stimulator: never started
    EXPECT_EQ(d.stats().list_passes, 0u);
    EXPECT_EQ(d.stats().errors_answered, 0u);
    return 0;
  });
  EXPECT_FALSE(hw.ergometer->faulted());

  // a pulled MOTOmed cable: the ergometer faults, the RehaStim is untouched (the session's
  // supervisor then stops it)
  sm2_emu.pull_link();
  EXPECT_TRUE(wait_for([&] { return hw.ergometer->faulted(); }, 1000ms));
  EXPECT_EQ(hw.stimulator->status().fault, devices::StimulatorFault::none);
  hw.stimulator->stop();
  EXPECT_TRUE(wait_for([&] { return !sm1_emu.with_device([](Rehastim1Device& d, double) { return d.stimulating(); }); }));
}

}  // namespace
}  // namespace fesctl::emulator
