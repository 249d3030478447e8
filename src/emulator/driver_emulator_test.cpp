// The ScienceMode drivers against the emulated devices over a real pseudo-terminal, both
// running in this process (the emulator in its own thread). Timing is measured and
// printed; assertions use only protocol-mandated limits with ample margin (device
// watchdog 1200 ms), never tight wall-clock thresholds.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>
#include <stdexcept>
#include <string>
#include <thread>

#include "allocation_counter.hpp"
#include "fesctl/devices/rehastim1/rehastim1_driver.hpp"
#include "fesctl/devices/rehastim2/rehastim2_driver.hpp"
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

// Kernel ids of this process's threads (/proc/self/task): the threads a constructor starts
// are the ones that appear across it.
std::vector<pid_t> thread_ids() {
  std::vector<pid_t> ids;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) {
    ids.push_back(static_cast<pid_t>(std::stol(e.path().filename().string())));
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}
std::vector<pid_t> new_threads(const std::vector<pid_t>& before, const std::vector<pid_t>& after) {
  std::vector<pid_t> out;
  std::set_difference(after.begin(), after.end(), before.begin(), before.end(), std::back_inserter(out));
  return out;
}
std::size_t allocations_of(const std::vector<pid_t>& threads) {
  std::size_t n = 0;
  for (pid_t t : threads) n += fesctl::testing::AllocationCounter::allocations_of_thread(t);
  return n;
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
  const std::vector<pid_t> before_driver = thread_ids();
  devices::Rehastim2Driver drv(emu.port());
  const std::vector<pid_t> port_threads = new_threads(before_driver, thread_ids());
  ASSERT_FALSE(port_threads.empty());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  drv.start(two_channels());
  auto p = pulses(20.0, 100.0);
  for (int k = 0; k < 10; ++k) {  // reach the steady state: list mode running, acks flowing
    drv.update(p);
    std::this_thread::sleep_for(5ms);
  }
  // Sends during the warm-up are not part of the measured window (the bound below is).
  const std::uint32_t sent_before = drv.status().updates_sent;
  const auto t0 = Clock::now();
  std::size_t allocations = 0;
  // The emulated device runs in this process too and may allocate: the caller's update()
  // is counted on the calling thread, the port thread by its own id.
  const std::size_t port_before = allocations_of(port_threads);
  for (int k = 0; k < 100; ++k) {  // 100 updates in ~0.5 s, t1 = 50 ms
    p[0].pulse_width_us = 100.0 + k;
    {
      fesctl::testing::AllocationCounter counter;
      drv.update(p);
      allocations += counter.count_this_thread();
    }
    std::this_thread::sleep_for(5ms);
  }
  const std::size_t port_allocations = allocations_of(port_threads) - port_before;
  const double elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::printf("[ allocs   ] update(): %zu, port thread in steady state: %zu (over %.0f ms; %zu while "
              "connecting and starting)\n",
              allocations, port_allocations, elapsed_ms, port_before);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(port_allocations, 0u);
  const std::uint32_t sent = drv.status().updates_sent - sent_before;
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

TEST(Rehastim1OverPty, UpdateAndThePortThreadAllocateNothingInSteadyState) {
  Rehastim1Emulator emu("", Rehastim1Device{});
  const std::vector<pid_t> before_driver = thread_ids();
  devices::Rehastim1Stimulator stim(emu.port());
  const std::vector<pid_t> port_threads = new_threads(before_driver, thread_ids());
  ASSERT_FALSE(port_threads.empty());
  devices::ChannelListConfig c;
  c.active[0] = c.active[1] = true;
  c.main_period_ms = 50.0;
  c.group_period_ms = 8.0;
  stim.start(c);
  auto p = pulses(20.0, 200.0);
  for (int k = 0; k < 10; ++k) {
    stim.update(p);
    std::this_thread::sleep_for(5ms);
  }
  std::size_t allocations = 0;
  const std::size_t port_before = allocations_of(port_threads);
  for (int k = 0; k < 100; ++k) {
    p[1].pulse_width_us = 200.0 + k;
    {
      fesctl::testing::AllocationCounter counter;
      stim.update(p);
      allocations += counter.count_this_thread();
    }
    std::this_thread::sleep_for(5ms);
  }
  const std::size_t port_allocations = allocations_of(port_threads) - port_before;
  std::printf("[ allocs   ] update(): %zu, port thread in steady state: %zu (%zu while starting)\n", allocations,
              port_allocations, port_before);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(port_allocations, 0u);
  stim.stop();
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

namespace fesctl::devices {
// The drivers' port threads hold their mutex while they write to the port; holding it here
// stands for a port thread stuck inside a write (a stalled link: up to ack_timeout_ms,
// 100 ms, per attempt), for as long as the test likes.
struct Rehastim2DriverTestAccess {
  static base::PiMutex& port_mutex(Rehastim2Driver& d) { return d.mutex_; }
};
struct Rehastim1StimulatorTestAccess {
  static base::PiMutex& port_mutex(Rehastim1Stimulator& s) { return s.mutex_; }
};
}  // namespace fesctl::devices

namespace fesctl::emulator {
namespace {

using namespace std::chrono_literals;
using test_support::wait_for;

// Runs `calls` on a thread of its own (the loop's) while the port thread's mutex is held for
// at least 200 ms, and says whether every call returned while it was still held. No timing
// threshold: a call that took the mutex could not return before it is released (the test
// then waits 2 s for it, a liveness bound, and fails). Also counts the calls' allocations.
template <class Calls>
bool returns_while_port_is_blocked(base::PiMutex& port_mutex, Calls calls, std::size_t& allocations) {
  std::atomic<bool> done{false};
  std::unique_lock held(port_mutex);
  const auto held_since = std::chrono::steady_clock::now();
  std::thread loop([&] {
    fesctl::testing::AllocationCounter counter;
    calls();
    allocations = counter.count_this_thread();
    done = true;
  });
  const bool returned = wait_for([&] { return done.load(); }, 2000ms);
  std::this_thread::sleep_until(held_since + 200ms);  // the port thread stays blocked 200 ms
  const bool returned_while_held = returned && done.load();
  held.unlock();
  loop.join();
  return returned_while_held;
}

TEST(Rehastim2OverPty, TheLoopsCallsNeverWaitForABlockedPortThread) {
  Rehastim2DeviceOptions o;
  o.motomed = true;
  Rehastim2Emulator emu("", Rehastim2Device{o});
  auto drv = std::make_shared<devices::Rehastim2Driver>(emu.port());
  ASSERT_TRUE(drv->wait_connected(3000ms));
  devices::Rehastim2Stimulator stim(drv);
  devices::MotomedErgometer ergo(drv);
  stim.start(two_channels());
  ergo.set_mode(devices::ErgometerMode::passive);
  ergo.set_motor_cadence_rpm(20.0);
  ASSERT_TRUE(wait_for([&] { return ergo.read().valid; }));
  std::size_t allocations = 1;
  const bool returned = returns_while_port_is_blocked(
      devices::Rehastim2DriverTestAccess::port_mutex(*drv),
      [&] {
        auto p = pulses(20.0, 100.0);
        for (int k = 0; k < 10; ++k) {  // ten ticks of what the loop calls
          p[1].pulse_width_us = 100.0 + k;
          (void)ergo.read();
          (void)stim.status();
          (void)ergo.faulted();
          stim.update(p);
          ergo.set_resistance(k % 3);
        }
      },
      allocations);
  EXPECT_TRUE(returned) << "update()/status()/read() waited for the port thread";
  EXPECT_EQ(allocations, 0u);
  // Once the port thread runs again it sends the newest pulses it was handed.
  EXPECT_TRUE(wait_for([&] {
    return emu.with_device([](Rehastim2Device& d, double) {
      return d.mode() == sm2::StimulationMode::started && d.pulses().channels[1].pulse_width_us == 109;
    });
  }));
  EXPECT_EQ(drv->diagnostics().updates_dropped, 0u);  // 10 updates fit the 16-entry ring
  // stop() does not wait either, and takes effect at once in status().
  std::size_t stop_allocations = 1;
  EXPECT_TRUE(returns_while_port_is_blocked(
      devices::Rehastim2DriverTestAccess::port_mutex(*drv),
      [&] {
        stim.stop();
        EXPECT_FALSE(stim.status().running);
      },
      stop_allocations));
  EXPECT_EQ(stop_allocations, 0u);
  EXPECT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim2Device& d, double) { return d.mode() == sm2::StimulationMode::start; });
  }));
  EXPECT_EQ(stim.status().fault, devices::StimulatorFault::none);
}

// A full ring is counted, never waited on: 40 updates while the port thread is blocked, 16
// fit, 24 are dropped (by hand: the ring holds 16), and the newest accepted one is sent.
TEST(Rehastim2OverPty, AFullCommandRingIsCountedNotWaitedOn) {
  Rehastim2Emulator emu("", Rehastim2Device{});
  devices::Rehastim2Driver drv(emu.port());
  ASSERT_TRUE(drv.wait_connected(3000ms));
  drv.start(two_channels());
  std::size_t allocations = 1;
  EXPECT_TRUE(returns_while_port_is_blocked(
      devices::Rehastim2DriverTestAccess::port_mutex(drv),
      [&] {
        auto p = pulses(20.0, 100.0);
        for (int k = 0; k < 40; ++k) {
          p[0].pulse_width_us = 100.0 + k;
          drv.update(p);
        }
      },
      allocations));
  EXPECT_EQ(drv.diagnostics().updates_dropped, 24u);
  EXPECT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim2Device& d, double) { return d.pulses().channels[0].pulse_width_us == 115; });
  }));
  drv.stop();
}

TEST(Rehastim1OverPty, TheLoopsCallsNeverWaitForABlockedPortThread) {
  Rehastim1Emulator emu("", Rehastim1Device{});
  devices::Rehastim1Stimulator stim(emu.port());
  devices::ChannelListConfig c;
  c.active[0] = c.active[1] = true;
  c.main_period_ms = 50.0;
  c.group_period_ms = 8.0;
  stim.start(c);
  std::size_t allocations = 1;
  EXPECT_TRUE(returns_while_port_is_blocked(
      devices::Rehastim1StimulatorTestAccess::port_mutex(stim),
      [&] {
        auto p = pulses(20.0, 150.0);
        for (int k = 0; k < 10; ++k) {
          p[1].pulse_width_us = 150.0 + k;
          (void)stim.status();
          stim.update(p);
        }
      },
      allocations));
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(wait_for([&] {
    return emu.with_device(
        [](Rehastim1Device& d, double) { return d.pulses().channels[1].pulse_width_us == 159; });
  }));
  stim.stop();
}

}  // namespace
}  // namespace fesctl::emulator
