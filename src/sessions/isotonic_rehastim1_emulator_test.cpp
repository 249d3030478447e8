// The isotonic rig with the thesis-era stimulator: a RehaStim (ScienceMode1) stimulates,
// the MOTOmed of a RehaStim2 (ScienceMode2, its stimulator never started) is the crank
// sensor and trainer -- `--devices rehastim1:A+motomed:B` -- through the drivers and the two
// byte-exact emulators over their ptys, which share one crank model (the virtual cyclist
// S1, same seed as the direct simulation). Test PRBS (open loop, the same pulse-width
// sequence) against the same test on the simulated devices: the cadence traces must agree
// up to what the links add (ActualValues at 50 Hz with 1 deg / 1 rpm resolution, updates
// taking effect at the next channel-list pass, the motor spin-up, two real-time threads).
//
// Runs in real time (30 s of Test PRBS + the spin-up, about 35 s of wall clock).

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fesctl/devices/sm1_codec.hpp"
#include "fesctl/emulator/emulator_runner.hpp"
#include "fesctl/emulator/shared_crank_model.hpp"
#include "fesctl/sessions/emulator_session_test_support.hpp"
#include "fesctl/sessions/isotonic_config.hpp"
#include "fesctl/sessions/isotonic_identification.hpp"
#include "fesctl/sessions/isotonic_rig.hpp"

namespace fesctl::sessions {
namespace {

using test_support::compare_cadence;
using test_support::out_dir;

IsotonicConfig sm1_config() {
  IsotonicConfig c = load_isotonic_config("examples/isotonic_cadence.toml");
  c.subject = "S1";
  c.stimulation.channels = table_6_1_channels();  // hardware needs them; = S1's own pattern
  c.prbs.duration_s = 30.0;
  c.prbs.trim_start_s = 6.0;
  return c;
}

/// Test PRBS's pulse-width sequence, as run_isotonic_session runs it.
runtime::SequenceCommand prbs_command(const IsotonicConfig& config) {
  return runtime::SequenceCommand(prbs_pulse_widths_us(config), config.Ts_s());
}

std::string construction_error(const std::string& devices, const char* expected_kind) {
  try {
    IsotonicRig rig(sm1_config(), devices, out_dir("sm1_refused"));
  } catch (const std::invalid_argument& e) {
    return std::string(expected_kind) == "invalid_argument" ? e.what() : std::string("invalid_argument: ") + e.what();
  } catch (const std::runtime_error& e) {
    return std::string(expected_kind) == "runtime_error" ? e.what() : std::string("runtime_error: ") + e.what();
  }
  return "no error";
}

TEST(IsotonicRigWithRehaStim1, PlainRehaStim1IsRefusedBeforeAnyPortIsOpened) {
  // the port does not exist: had the rig opened it, the error would be a runtime_error
  const std::string e = construction_error("rehastim1:/nonexistent/ttyUSB0", "invalid_argument");
  EXPECT_NE(e.find("needs a crank sensor / trainer"), std::string::npos) << e;
  EXPECT_NE(e.find("rehastim1:/nonexistent/ttyUSB0+motomed:PORT"), std::string::npos) << e;
  const std::string m = construction_error("motomed:/nonexistent/ttyUSB1", "invalid_argument");
  EXPECT_NE(m.find("needs a stimulator"), std::string::npos) << m;
  EXPECT_NE(m.find("rehastim1:PORT+motomed:/nonexistent/ttyUSB1"), std::string::npos) << m;
}

TEST(IsotonicRigWithRehaStim1, TheCompositeGetsAsFarAsOpeningThePorts) {
  // every check without hardware passes for Table 6.1's 6 channels at 20 Hz -- among them
  // (5.30) t2 = 6 ms >= 1.5 * max(4, 2) and (5.31) t1 = 50 ms >= 1 * 6 + 1.5 ms -- so the
  // first error is the stimulator's missing port
  const std::string e =
      construction_error("rehastim1:/nonexistent/ttyUSB0+motomed:/nonexistent/ttyUSB1", "runtime_error");
  EXPECT_NE(e.find("/nonexistent/ttyUSB0"), std::string::npos) << e;
}

TEST(IsotonicRigWithRehaStim1, TestPrbsThroughBothEmulatorsGivesTheCadenceOfTheDirectSimulation) {
  if (std::getenv("FESCTL_SKIP_REALTIME") != nullptr) GTEST_SKIP() << "FESCTL_SKIP_REALTIME is set";
  const test_support::RealTimeTestLock turn;  // not side by side with another real-time test
  const IsotonicConfig config = sm1_config();
  IsotonicRig sim(config, "sim", out_dir("sm1_sim"));
  runtime::SequenceCommand sim_command = prbs_command(config);
  const TestRecord a = sim.run_test("prbs", sim_command, runtime::StepSchedule(0.0),
                                    runtime::StepSchedule(config.prbs.resistance), config.prbs.duration_s);
  ASSERT_TRUE(a.loop.completed());

  // the emulated rig: one crank (S1 on gear g x 0.04 N m s, at rest at power-on, the
  // MOTOmed's motor brings it up to speed) for the RehaStim's pulses and the MOTOmed's
  // ActualValues, both runners on one clock
  const auto crank = std::make_shared<emulator::SharedCrankModel>(
      emulator::make_crank_model("S1", {}, 0.04, 0.0, config.seed));
  emulator::Rehastim2DeviceOptions motomed_options;
  motomed_options.motomed = true;
  motomed_options.crank_model = crank;
  const auto epoch = std::chrono::steady_clock::now();
  emulator::Rehastim1Emulator sm1_emu("", emulator::Rehastim1Device{crank}, epoch);
  emulator::Rehastim2Emulator sm2_emu("", emulator::Rehastim2Device{motomed_options}, epoch);
  IsotonicConfig hw_config = config;
  hw_config.nominal_resistance = 10.0;  // resistance factor 1 = MOTOmed gear 10 = S1's nominal 0.4 N m s
  double link_latency_s = 0.0;
  TestRecord b;
  {
    IsotonicRig hw(hw_config, "rehastim1:" + sm1_emu.port() + "+motomed:" + sm2_emu.port(), out_dir("sm1_emulator"));
    link_latency_s = hw.link_latency_s();
    runtime::SequenceCommand hw_command = prbs_command(hw_config);
    b = hw.run_test("prbs", hw_command, runtime::StepSchedule(0.0), runtime::StepSchedule(hw_config.prbs.resistance),
                    hw_config.prbs.duration_s);
  }
  EXPECT_TRUE(b.spun_up) << "spin-up took " << b.spin_up_s << " s";
  ASSERT_TRUE(b.loop.completed());

  // the links' latency, compensated in the pattern: the RehaStim's update waits half a
  // 50 ms pass and takes 19 bytes (1 + 3 per channel) of 12 bits (8N2) at 115200 baud;
  // the ActualValues sample is 10 ms old on average plus 16 bytes of 11 bits at 460800 baud
  // (hand: 25 + 1.979 + 10 + 0.382 ms)
  EXPECT_NEAR(link_latency_s, 0.025 + 19 * 12 / 115200.0 + 0.010 + 16 * 11 / 460800.0, 2e-6);

  ASSERT_EQ(a.cadence_rpm.size(), b.cadence_rpm.size());
  const test_support::CadenceComparison cmp = compare_cadence(a.cadence_rpm, b.cadence_rpm, 40);  // after 2 s
  std::cout << "Test PRBS (RehaStim + MOTOmed link): mean cadence " << cmp.mean_a_rpm << " (direct) vs "
            << cmp.mean_b_rpm << " rpm (emulators), RMS difference " << cmp.rms_difference_rpm
            << " rpm; spin-up " << b.spin_up_s << " s, wall " << b.wall_time_s << " s\n";
  // Tolerances from measurements (Release, 2-core machine at load 3-5): five runs gave
  // mean(direct) - mean(emulators) = 1.0 .. 1.5 rpm (the emulated rig a little slower: the
  // pulses wait for the RehaStim's 50 ms pass grid, compensated only on average) and an RMS
  // difference of 1.9 .. 2.4 rpm; the limits add ~1 rpm of margin for the timing noise of
  // a loaded or sanitized build. A systematic fault is far outside: 25 % more trainer load
  // (0.05 instead of 0.04 N m s per gear) gave a mean 7.2 rpm lower and 7.4 rpm RMS; the
  // direct simulation with seeds 2..6 (another PRBS phase) differs from seed 1 by 4.8 .. 8.2
  // rpm RMS, its means spread over 45.8 .. 51.0 rpm.
  EXPECT_NEAR(cmp.mean_b_rpm, cmp.mean_a_rpm, 2.5);
  EXPECT_LT(cmp.rms_difference_rpm, 3.5);

  // both devices saw clean links; the RehaStim2's stimulator was never started, every
  // pulse came from the RehaStim (one list pass per 50 ms)
  const emulator::Rehastim1DeviceStats s1 = sm1_emu.with_device([](emulator::Rehastim1Device& d, double) {
    EXPECT_EQ(d.decoder_counters().errors(), 0u);
    return d.stats();
  });
  EXPECT_EQ(s1.nacks, 0u);
  EXPECT_GT(static_cast<double>(s1.list_passes), 0.9 * config.prbs.duration_s / 0.05);
  sm2_emu.with_device([](emulator::Rehastim2Device& d, double) {
    EXPECT_EQ(d.stats().watchdog_expiries, 0u);
    EXPECT_EQ(d.stats().errors_answered, 0u);
    EXPECT_EQ(d.decoder_counters().errors(), 0u);
    EXPECT_EQ(d.stats().list_passes, 0u);
    EXPECT_EQ(d.stats().single_pulses, 0u);
    EXPECT_GT(d.stats().actual_values_sent, 1000u);
    return 0;
  });
  EXPECT_GT(crank->total_charge_uC(), 0.0);
}

}  // namespace
}  // namespace fesctl::sessions
