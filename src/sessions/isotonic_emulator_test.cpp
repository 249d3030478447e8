// The isotonic cadence session over a pseudo-terminal, through the drivers and the
// byte-exact RehaStim2 + MOTOmed emulator, against the same session on the simulated
// devices: the same virtual cyclist (S1, same seed), the same pattern (thesis Table 6.1)
// and the same trainer load (MOTOmed gear 10 x 0.04 N m s = S1's nominal 0.4 N m s).
// What differs is only the link: ActualValues at 50 Hz with 1 deg / 1 rpm resolution
// instead of the simulated encoder, updates taking effect at the next channel-list pass,
// the motor spin-up before each test, and the scheduling of two real-time threads.
//
// Runs in real time (about 110 s of wall clock); the tolerances are the spread of the
// direct simulation itself over seeds 1..6 (docs/devices.md, "Same results"), so a
// systematic difference of the link (a lost sample of delay, wrong load, wrong angle
// convention, a mis-wired channel) fails while the timing noise does not.

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "fesctl/emulator/emulator_runner.hpp"
#include "fesctl/sessions/isotonic_rig.hpp"
#include "fesctl/sessions/isotonic_session.hpp"
#include "fesctl/sessions/emulator_session_test_support.hpp"

namespace fesctl::sessions {
namespace {

using test_support::column;
using test_support::compare_cadence;
using test_support::num;
using test_support::out_dir;

IsotonicConfig equivalence_config() {
  IsotonicConfig c = load_isotonic_config("examples/isotonic_cadence.toml");
  c.subject = "S1";
  c.stimulation.channels = table_6_1_channels();  // hardware needs them; = S1's own pattern
  c.compare_without_sd = false;
  c.prbs.duration_s = 60.0;
  c.prbs.trim_start_s = 6.0;
  c.ct.duration_s = 25.0;
  c.ct.reference_rpm = runtime::StepSchedule(50.0, {{5.0, 60.0}, {15.0, 40.0}});
  c.dr.duration_s = 20.0;
  c.dr.resistance = runtime::StepSchedule(1.0, {{5.0, 0.6}, {12.0, 1.5}});
  return c;
}

TEST(IsotonicSessionOverEmulator, GivesTheResultsOfTheDirectSimulation) {
  if (std::getenv("FESCTL_SKIP_REALTIME") != nullptr) GTEST_SKIP() << "FESCTL_SKIP_REALTIME is set";
  const test_support::RealTimeTestLock turn;  // not side by side with another real-time test
  const IsotonicConfig sim_config = equivalence_config();
  IsotonicSessionOptions sim_options;
  sim_options.out_dir = out_dir("sim");
  sim_options.plots = false;
  const IsotonicSessionResult sim = run_isotonic_session(sim_config, sim_options);

  IsotonicConfig hw_config = sim_config;
  hw_config.nominal_resistance = 10.0;  // resistance factor 1 = MOTOmed gear 10
  emulator::Rehastim2DeviceOptions device;
  device.motomed = true;
  device.rider = "S1";
  device.gear_resistance_Nms = 0.04;
  device.seed = sim_config.seed;
  emulator::Rehastim2Emulator emu("", emulator::Rehastim2Device{device});
  IsotonicSessionOptions hw_options;
  hw_options.out_dir = out_dir("emulator");
  hw_options.plots = false;
  hw_options.devices = "rehastim2:" + emu.port();
  const IsotonicSessionResult hw = run_isotonic_session(hw_config, hw_options);

  const nlohmann::json& a = sim.summary;
  const nlohmann::json& b = hw.summary;
  ASSERT_TRUE(sim.design_accepted);
  ASSERT_TRUE(hw.design_accepted) << b.dump(1);
  EXPECT_TRUE(sim.all_tests_completed) << a["stop_reasons"].dump();
  EXPECT_TRUE(hw.all_tests_completed) << b["stop_reasons"].dump();
  for (const char* t : {"prbs", "ct", "dr"}) EXPECT_TRUE(b["timing"][t].value("spun_up", false)) << t;
  // the link's latency is known and compensated: half a 50 ms pass + 32 bytes of update, 10 ms sample age + 16 bytes
  // of ActualValues, 11 bits a byte at 460800 baud (by hand: 25 + 0.764 + 10 + 0.382 ms)
  EXPECT_NEAR(b["link_latency_s"].get<double>(), 0.025 + 0.000764 + 0.010 + 0.000382, 2e-6);
  EXPECT_EQ(a["link_latency_s"].get<double>(), 0.0);

  // Test PRBS: the same pulse-width sequence, so the cadence traces themselves must agree
  const std::vector<double> ca = column(sim_options.out_dir + "/logs/prbs.csv", "cadence_rpm");
  const std::vector<double> cb = column(hw_options.out_dir + "/logs/prbs.csv", "cadence_rpm");
  ASSERT_EQ(ca.size(), cb.size());
  const test_support::CadenceComparison cmp = compare_cadence(ca, cb, 40);  // after the first 2 s
  std::cout << "Test PRBS: mean cadence " << cmp.mean_a_rpm << " (direct) vs " << cmp.mean_b_rpm
            << " rpm (emulator), RMS difference " << cmp.rms_difference_rpm << " rpm\n";
  EXPECT_NEAR(cmp.mean_b_rpm, cmp.mean_a_rpm, 2.0);
  EXPECT_LT(cmp.rms_difference_rpm, 3.0);

  // The identified model and what it leads to. Identification from 54 s of data is the
  // noisy step: nk is not compared (the correlation test is inconclusive for the direct
  // simulation too; seeds 1..6 of it choose nk from 2 to 10), nor the gain margin, which
  // follows nk (one run through the link gave 7.16 against 5.41 with nk 7 against 9). The
  // tolerances below are the spread of the direct simulation over seeds 1..6 (K 0.17-0.25
  // rpm/us, tau 2.0-3.4 s, CT rise time 1.6-3.1 s, CT RMS error 4.8-5.5 rpm, DR maximum
  // deviation 8.3-12.6 rpm): the link must not make the session a different one.
  EXPECT_NEAR(num(b, {"model", "dc_gain"}), num(a, {"model", "dc_gain"}), 0.25 * num(a, {"model", "dc_gain"}));
  EXPECT_NEAR(num(b, {"model", "time_constant_s"}), num(a, {"model", "time_constant_s"}),
              0.5 * num(a, {"model", "time_constant_s"}));
  EXPECT_NEAR(num(b, {"ct", "rise_time_s"}), num(a, {"ct", "rise_time_s"}), 1.0);
  EXPECT_NEAR(num(b, {"ct", "rms_error_rpm"}), num(a, {"ct", "rms_error_rpm"}), 1.0);
  EXPECT_NEAR(num(b, {"dr", "max_deviation_rpm"}), num(a, {"dr", "max_deviation_rpm"}), 4.0);

  // Tests CT and DR: the pulse width the integral action settles at for the same cadence
  // is the plant's, whatever the controller -- the link must deliver the same stimulation
  for (const char* test : {"ct", "dr"}) {
    const nlohmann::json& sa = a[test]["segments"];
    const nlohmann::json& sb = b[test]["segments"];
    ASSERT_EQ(sa.size(), sb.size()) << test;
    for (std::size_t i = 0; i < sa.size(); ++i) {
      const double pw_a = sa[i]["mean_pulse_width_us"].get<double>();
      const double pw_b = sb[i]["mean_pulse_width_us"].get<double>();
      std::cout << test << " segment " << i << ": mean pulse width " << pw_a << " (direct) vs " << pw_b
                << " us (emulator)\n";
      EXPECT_NEAR(pw_b, pw_a, 0.05 * pw_a) << test << " segment " << i;
    }
  }

  // the same emulated device saw a clean link
  emu.with_device([](emulator::Rehastim2Device& d, double) {
    EXPECT_EQ(d.stats().watchdog_expiries, 0u);
    EXPECT_EQ(d.stats().errors_answered, 0u);
    EXPECT_EQ(d.decoder_counters().errors(), 0u);
    return 0;
  });
}


// The spin-up gives up after spin_up_timeout_s and the test starts anyway (the supervisor
// decides): with a 0.1 s timeout the 0.5 s hold cannot be met. (With the default timeout
// the rig spins up: GivesTheResultsOfTheDirectSimulation checks `spun_up` of every test.)
TEST(IsotonicSessionOverEmulator, SpinUpGivesUpAfterItsTimeoutAndTheTestStillRuns) {
  if (std::getenv("FESCTL_SKIP_REALTIME") != nullptr) GTEST_SKIP() << "FESCTL_SKIP_REALTIME is set";
  IsotonicConfig config = equivalence_config();
  config.nominal_resistance = 10.0;
  config.spin_up_timeout_s = 0.1;
  emulator::Rehastim2DeviceOptions device;
  device.motomed = true;
  device.rider = "S1";
  device.gear_resistance_Nms = 0.04;
  emulator::Rehastim2Emulator emu("", emulator::Rehastim2Device{device});
  IsotonicRig rig(config, "rehastim2:" + emu.port(), out_dir("spin_up"));
  runtime::SequenceCommand constant({300.0}, config.Ts_s());
  const TestRecord rec =
      rig.run_test("short", constant, runtime::StepSchedule(0.0), runtime::StepSchedule(1.0), 1.0);
  EXPECT_FALSE(rec.spun_up);
  EXPECT_GE(rec.spin_up_s, 0.1);
  EXPECT_GT(rec.loop.ticks, 0);  // the test ran
}

}  // namespace
}  // namespace fesctl::sessions
