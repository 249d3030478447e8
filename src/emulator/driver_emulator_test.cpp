// The ScienceMode drivers against the emulated devices over a real pseudo-terminal, both
// running in this process (the emulator in its own thread). Timing is measured and
// printed; assertions use only protocol-mandated limits with ample margin (device
// watchdog 1200 ms), never tight wall-clock thresholds.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>

#include "allocation_counter.hpp"
#include "fesctl/devices/rehastim1_driver.hpp"
#include "fesctl/devices/rehastim2_driver.hpp"
#include "fesctl/emulator/emulator_runner.hpp"
#include "fesctl/emulator/wait_for_test_support.hpp"

namespace fesctl::emulator {
namespace {

namespace sm2 = devices::sm2;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

using test_support::wait_for;

devices::ChannelListConfig two_channels() {
  devices::ChannelListConfig c;
  c.active[0] = c.active[1] = true;
  c.main_period_ms = 50.0;
  c.group_period_ms = 8.0;
  return c;
}

void print_gaps(const char* what, const devices::GapStatistics& g) {
  std::printf("[ gaps     ] %s: n=%llu min=%.2f mean=%.2f max=%.2f ms\n", what,
              static_cast<unsigned long long>(g.count), g.count ? g.min_ms : 0.0, g.mean_ms(),
              g.max_ms);
}

std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses(double mA, double us) {
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> p{};
  for (auto& c : p) c = {mA, us, devices::PulseMode::single};
  return p;
}


TEST(Rehastim2OverPty, HandshakeStartUpdateQueryStop) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::Rehastim2Driver drv(emu.port());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  EXPECT_EQ(drv.diagnostics().protocol_version, sm2::kProtocolVersion);
  EXPECT_EQ(drv.query_stimulation_mode(1000ms), sm2::StimulationMode::start);
  drv.start(two_channels());
  EXPECT_TRUE(drv.status().running);
  EXPECT_EQ(emu.with_device([](Rehastim2Device& d, double) { return d.mode(); }),
            sm2::StimulationMode::initialised);
  // 41.2 mA rounds to the 2 mA grid: 42 mA; 250.4 us -> 250 us.
  const auto p = pulses(41.2, 250.4);
  drv.update(p);
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device([](Rehastim2Device& d, double) {
      return d.mode() == sm2::StimulationMode::started && d.pulses().count == 2 &&
             d.pulses().channels[1].current_mA == 42;
    });
  }));
  EXPECT_EQ(emu.with_device([](Rehastim2Device& d, double) { return d.pulses().channels[0].pulse_width_us; }), 250);
  EXPECT_EQ(drv.query_stimulation_mode(1000ms), sm2::StimulationMode::started);
  drv.stop();
  EXPECT_FALSE(drv.status().running);
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim2Device& d, double) { return d.mode() == sm2::StimulationMode::start; });
  }));
  const devices::Rehastim2Diagnostics diag = drv.diagnostics();
  EXPECT_EQ(diag.decoder.errors(), 0u);
  EXPECT_EQ(diag.stale_acks, 0u);
  EXPECT_EQ(drv.status().fault, devices::StimulatorFault::none);
  EXPECT_EQ(emu.with_device([](Rehastim2Device& d, double) { return d.stats().errors_answered; }), 0u);
}

TEST(Rehastim2OverPty, UpdatesAreRateLimitedToTheMainPeriodAndAllocateNothing) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::Rehastim2Driver drv(emu.port());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  drv.start(two_channels());
  auto p = pulses(20.0, 100.0);
  const auto t0 = Clock::now();
  std::size_t allocations = 0;
  for (int k = 0; k < 100; ++k) {  // 100 updates in ~0.5 s, t1 = 50 ms
    p[0].pulse_width_us = 100.0 + k;
    {
      fesctl::testing::AllocationCounter counter;
      drv.update(p);
      allocations += counter.count();
    }
    std::this_thread::sleep_for(5ms);
  }
  const double elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  EXPECT_EQ(allocations, 0u);
  const std::uint32_t sent = drv.status().updates_sent;
  std::printf("[ rate     ] %u StartChannelListMode in %.0f ms for 100 update() calls\n", sent,
              elapsed_ms);
  // At most one per t1 (+1 for the first), and clearly fewer than the calls.
  EXPECT_LE(sent, static_cast<std::uint32_t>(elapsed_ms / 50.0) + 2u);
  EXPECT_GE(sent, 2u);
  drv.stop();
}

TEST(Rehastim2OverPty, WatchdogKeepsTheIdleLinkAlive) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::Rehastim2Driver drv(emu.port());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  std::this_thread::sleep_for(2500ms);  // > 2 device watchdog timeouts of silence
  const Rehastim2DeviceStats st = emu.with_device([](Rehastim2Device& d, double) { return d.stats(); });
  EXPECT_EQ(st.watchdog_expiries, 0u);
  EXPECT_EQ(st.handshakes, 1u);
  print_gaps("device view, idle", st.rx_gaps);
  print_gaps("driver view, idle", drv.diagnostics().tx_gaps);
  EXPECT_GE(st.rx_gaps.count, 8u);
  EXPECT_LT(st.rx_gaps.max_ms, 1200.0);  // the protocol's watchdog timeout
}

TEST(Rehastim2OverPty, PulledLinkLatchesLinkLostAndSaysWhy) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::Rehastim2Driver drv(emu.port());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  drv.start(two_channels());
  drv.update(pulses(30.0, 200.0));
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim2Device& d, double) { return d.mode() == sm2::StimulationMode::started; });
  }));
  const auto t_pull = Clock::now();
  emu.pull_link();
  ASSERT_TRUE(wait_for([&] { return drv.status().fault != devices::StimulatorFault::none; }));
  const double latency_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - t_pull).count();
  std::printf("[ pulled   ] link_lost latched %.2f ms after the cable was pulled (t1 = 50 ms)\n",
              latency_ms);
  const devices::StimulatorStatus s = drv.status();
  EXPECT_EQ(s.fault, devices::StimulatorFault::link_lost);
  EXPECT_FALSE(s.running);
  EXPECT_NE(s.detail().find("serial port"), std::string_view::npos) << s.detail();
  EXPECT_LT(latency_ms, 1200.0);
  EXPECT_THROW(drv.start(two_channels()), std::runtime_error);
}

TEST(Rehastim2OverPty, DeafDeviceIsDetectedByAckTimeoutAndStopsOnItsWatchdog) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::Rehastim2Driver drv(emu.port());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  drv.start(two_channels());
  drv.update(pulses(30.0, 200.0));
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim2Device& d, double) { return d.mode() == sm2::StimulationMode::started; });
  }));
  emu.with_device([](Rehastim2Device& d, double) { d.set_deaf(true); return 0; });
  drv.update(pulses(32.0, 200.0));  // its ack never comes
  ASSERT_TRUE(wait_for([&] { return drv.status().fault != devices::StimulatorFault::none; }));
  EXPECT_EQ(drv.status().fault, devices::StimulatorFault::link_lost);
  EXPECT_NE(drv.status().detail().find("StartChannelListMode"), std::string_view::npos)
      << drv.status().detail();
  EXPECT_GE(drv.diagnostics().ack_timeouts, 1u);
  // The device, hearing nothing, stops on its own watchdog and restarts the handshake.
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device([](Rehastim2Device& d, double) { return d.stats().watchdog_expiries; }) > 0;
  }));
  EXPECT_EQ(emu.with_device([](Rehastim2Device& d, double) { return d.mode(); }),
            sm2::StimulationMode::start);
}

TEST(Rehastim2OverPty, StimulationErrorLatchesDeviceErrorUntilRestart) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::Rehastim2Driver drv(emu.port());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  drv.start(two_channels());
  drv.update(pulses(30.0, 200.0));
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim2Device& d, double) { return d.mode() == sm2::StimulationMode::started; });
  }));
  emu.with_device([](Rehastim2Device& d, double t) {
    d.inject_stimulation_error(sm2::kElectrodeError, t);
    return 0;
  });
  ASSERT_TRUE(wait_for([&] { return drv.status().fault != devices::StimulatorFault::none; }));
  EXPECT_EQ(drv.status().fault, devices::StimulatorFault::device_error);
  EXPECT_NE(drv.status().detail().find("electrode"), std::string_view::npos) << drv.status().detail();
  EXPECT_FALSE(drv.status().running);
  drv.update(pulses(30.0, 200.0));  // ignored while latched
  std::this_thread::sleep_for(150ms);
  EXPECT_EQ(emu.with_device([](Rehastim2Device& d, double) { return d.mode(); }),
            sm2::StimulationMode::start);
  drv.start(two_channels());  // operator re-arm
  EXPECT_EQ(drv.status().fault, devices::StimulatorFault::none);
  drv.update(pulses(30.0, 200.0));
  EXPECT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim2Device& d, double) { return d.mode() == sm2::StimulationMode::started; });
  }));
  drv.stop();
}

TEST(Rehastim2OverPty, DeviceResetLatchesLinkLostAndTheDriverReconnects) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::Rehastim2Driver drv(emu.port());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  drv.start(two_channels());
  drv.update(pulses(30.0, 200.0));
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim2Device& d, double) { return d.mode() == sm2::StimulationMode::started; });
  }));
  emu.with_device([](Rehastim2Device& d, double t) { d.inject_reset(t); return 0; });
  ASSERT_TRUE(wait_for([&] { return drv.status().fault != devices::StimulatorFault::none; }));
  EXPECT_EQ(drv.status().fault, devices::StimulatorFault::link_lost);
  EXPECT_NE(drv.status().detail().find("handshake"), std::string_view::npos);
  EXPECT_TRUE(wait_for([&] {
    return emu.with_device([](Rehastim2Device& d, double) { return d.connected(); });
  }));
  EXPECT_EQ(emu.with_device([](Rehastim2Device& d, double) { return d.stats().handshakes; }), 2u);
}

TEST(Rehastim2OverPty, LimitViolationStopsAndBadTimingIsRefusedBeforeSending) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::Rehastim2Driver drv(emu.port());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  devices::ChannelListConfig bad = two_channels();
  bad.max_pulse_mode = devices::PulseMode::triplet;
  bad.main_period_ms = 20.0;  // 3 * 8 ms > 20 ms
  const std::uint64_t before =
      emu.with_device([](Rehastim2Device& d, double) { return d.stats().frames_received; });
  try {
    drv.start(bad);
    ADD_FAILURE() << "start() accepted t1 < n_pg * t2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("n_pg"), std::string::npos) << e.what();
  }
  std::this_thread::sleep_for(20ms);
  const std::uint64_t init_count = emu.with_device([](Rehastim2Device& d, double) {
    return d.mode() == sm2::StimulationMode::start ? 0 : 1;
  });
  EXPECT_EQ(init_count, 0u);
  (void)before;
  drv.start(two_channels());
  drv.update(pulses(140.0, 200.0));  // above the device's 130 mA
  EXPECT_EQ(drv.status().fault, devices::StimulatorFault::limit_violation);
  EXPECT_NE(drv.status().detail().find("140.0 mA"), std::string_view::npos) << drv.status().detail();
  EXPECT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim2Device& d, double) { return d.mode() == sm2::StimulationMode::start; });
  }));
}

TEST(MotomedOverPty, ErgometerInterfaceReadsActualValuesAndSetsThePhase) {
  Rehastim2DeviceOptions o;
  o.motomed = true;
  Rehastim2Emulator emu("", Rehastim2Device{o});
  auto drv = std::make_shared<devices::Rehastim2Driver>(emu.port());
  ASSERT_TRUE(drv->wait_connected(3000ms));
  devices::MotomedErgometer ergo(drv);
  ergo.set_mode(devices::ErgometerMode::passive);
  ergo.set_motor_cadence_rpm(30.0);
  ergo.set_resistance(4.0);
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device([](Rehastim2Device& d, double) { return d.motomed_mode() == 2; });
  }));
  const devices::CrankSample a = ergo.read();
  std::this_thread::sleep_for(1000ms);
  const devices::CrankSample b = ergo.read();
  EXPECT_TRUE(b.valid);
  const std::uint32_t samples = b.sequence - a.sequence;
  std::printf("[ motomed  ] %u ActualValues in 1 s, cadence %.1f rpm\n", samples, b.cadence_rpm);
  EXPECT_GE(samples, 25u);  // nominal 50 (every 20 ms); generous for a loaded machine
  EXPECT_LE(samples, 60u);
  EXPECT_NEAR(b.cadence_rpm, 29.0, 3.0);  // the passive motor at 30 rpm (P control offset)
  EXPECT_LT(b.torque_Nm, 0.0);            // the motor drives: negative torque
  EXPECT_FALSE(ergo.faulted());
  emu.with_device([](Rehastim2Device& d, double t) {
    d.inject_motomed_error(sm2::Result::motomed_connection_error, t);
    return 0;
  });
  EXPECT_TRUE(wait_for([&] { return ergo.faulted(); }));
}

TEST(Rehastim1OverPty, InitUpdateStopAndTimingRefusedBeforeSending) {
  Rehastim1Emulator emu("", Rehastim1Device{});
  devices::Rehastim1Stimulator stim(emu.port());
  devices::ChannelListConfig c;
  for (int ch = 0; ch < 8; ++ch) c.active[ch] = true;
  c.main_period_ms = 13.0;  // doublets need 2 * 6 + 1.5 = 13.5 ms (5.31)
  c.group_period_ms = 6.0;
  c.max_pulse_mode = devices::PulseMode::doublet;
  try {
    stim.start(c);
    ADD_FAILURE() << "start() accepted a (5.31) violation";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(5.31)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(emu.with_device([](Rehastim1Device& d, double) { return d.stats().commands; }), 0u);
  c.main_period_ms = 13.5;
  stim.start(c);
  EXPECT_TRUE(stim.status().running);
  auto p = pulses(21.0, 305.0);  // 21 mA -> 22 mA (2 mA grid)
  p[2].mode = devices::PulseMode::doublet;
  stim.update(p);
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device([](Rehastim1Device& d, double) {
      return d.stimulating() && d.pulses().channels[2].mode == 1 &&
             d.pulses().channels[7].current_mA == 22;
    });
  }));
  std::this_thread::sleep_for(100ms);
  stim.stop();
  ASSERT_TRUE(wait_for([&] {
    return emu.with_device([](Rehastim1Device& d, double) { return !d.initialised(); });
  }));
  EXPECT_EQ(stim.status().fault, devices::StimulatorFault::none);
  EXPECT_EQ(emu.with_device([](Rehastim1Device& d, double) { return d.stats().nacks; }), 0u);
  EXPECT_GT(emu.with_device([](Rehastim1Device& d, double) { return d.stats().list_passes; }), 3u);
}

TEST(Rehastim1OverPty, PulledLinkLatchesLinkLost) {
  Rehastim1Emulator emu("", Rehastim1Device{});
  devices::Rehastim1Stimulator stim(emu.port());
  devices::ChannelListConfig c;
  c.active[0] = true;
  c.main_period_ms = 50.0;
  c.group_period_ms = 5.0;
  stim.start(c);
  stim.update(pulses(20.0, 200.0));
  emu.pull_link();
  ASSERT_TRUE(wait_for([&] { return stim.status().fault != devices::StimulatorFault::none; }));
  EXPECT_EQ(stim.status().fault, devices::StimulatorFault::link_lost);
  EXPECT_FALSE(stim.status().running);
}

}  // namespace
}  // namespace fesctl::emulator
