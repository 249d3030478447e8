// The fault drill through the ScienceMode2 driver on the RehaStim2 + MOTOmed emulator (its
// pty, wall-clock time): a stale crank sample and a pulled serial cable (the pty's master
// closed). Real time: skipped when FESCTL_SKIP_REALTIME is set.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "fesctl/emulator/emulator_runner.hpp"
#include "fesctl/emulator/rehastim2_device.hpp"
#include "fesctl/sessions/faults/fault_drill.hpp"
#include "fesctl/sessions/isotonic/emulator_session_test_support.hpp"
#include "fesctl/sessions/isotonic/isotonic_config.hpp"

namespace fesctl::sessions {
namespace {

TEST(FaultDrillOverEmulator, StaleSampleAndPulledCableStopTheLoopWithinOnePeriod) {
  if (std::getenv("FESCTL_SKIP_REALTIME") != nullptr) GTEST_SKIP() << "FESCTL_SKIP_REALTIME is set";
  const test_support::RealTimeTestLock turn;
  for (const FaultKind kind : {FaultKind::stale_sensor, FaultKind::serial_link_loss}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    emulator::Rehastim2DeviceOptions device;
    device.motomed = true;
    device.rider = "S1";
    emulator::Rehastim2Emulator emu("", emulator::Rehastim2Device{device});
    FaultDrillOptions o;
    o.config.subject = "S1";
    o.config.stimulation.channels = table_6_1_channels();  // hardware needs them; = S1's own pattern
    o.devices = "rehastim2:" + emu.port();
    o.faults = {kind};
    o.log_dir = test_support::out_dir(std::string("faults_") + std::string(to_string(kind)));
    double pulled_at_s = -1.0;  // the emulator's clock
    o.pull_link = [&] {
      pulled_at_s = emu.with_device([](emulator::Rehastim2Device&, double t_s) { return t_s; });
      emu.pull_link();
    };
    const FaultDrillResult r = run_fault_drill(o);
    ASSERT_EQ(r.faults.size(), 1u);
    const FaultOutcome& f = r.faults[0];
    // the loop's side: the supervisor stops with the fault's reason and the driver gets
    // no pulse after one period (the link is detected lost by the failing port)
    EXPECT_TRUE(f.stopped) << runtime::to_string(f.stop_reason);
    EXPECT_LE(f.time_to_zero_stimulation_ms, f.stim_period_ms);
    EXPECT_EQ(f.pulses_beyond_limits, 0);
    EXPECT_GT(f.pulses_received, 0);
    if (kind == FaultKind::serial_link_loss) {  // give the device's watchdog its time
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    }
    const emulator::Rehastim2DeviceStats stats =
        emu.with_device([](emulator::Rehastim2Device& d, double) { return d.stats(); });
    std::printf("[ device   ] last pulse %.3f s, stopped %.3f s (%s), pulled %.3f s, %llu passes\n",
                stats.last_pulse_t_s, stats.stimulation_stopped_t_s, stats.last_stop_reason.c_str(),
                pulled_at_s, static_cast<unsigned long long>(stats.list_passes));
    if (kind == FaultKind::stale_sensor) {
      // the stop reached the device: its last pass with current was before the stop
      EXPECT_GE(stats.stimulation_stopped_t_s, 0.0) << stats.last_stop_reason;
    } else {
      // the device's side: a cable that is out carries no stop; the device stimulates on
      // until its watchdog (1200 ms after the last packet it heard) stops it
      ASSERT_GE(pulled_at_s, 0.0);
      const double device_on_ms = 1000.0 * (stats.last_pulse_t_s - pulled_at_s);
      std::printf(
          "[ pulled   ] the device stimulated %.0f ms after the cable was pulled (watchdog %.0f ms)\n",
          device_on_ms, device.watchdog_timeout_ms);
      EXPECT_EQ(stats.watchdog_expiries, 1u);
      EXPECT_LE(device_on_ms, device.watchdog_timeout_ms + f.stim_period_ms);
    }
  }
}

}  // namespace
}  // namespace fesctl::sessions
