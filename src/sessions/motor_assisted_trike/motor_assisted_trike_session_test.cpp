#include "fesctl/sessions/motor_assisted_trike/motor_assisted_trike_session.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "fesctl/config/docs_archive.hpp"
#include "test_output_dir.hpp"

namespace fesctl::sessions {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_motor_assisted_trike_config(text, "t.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(MotorAssistedTrikeConfig, ReadsTheExampleAndRejectsBadKeysNamingThem) {
  const MotorAssistedTrikeConfig c = load_motor_assisted_trike_config("examples/motor_assisted_trike.toml");
  EXPECT_DOUBLE_EQ(c.cadence_rpm, 40.0);
  EXPECT_EQ(c.power.levels_W.size(), c.power.step_times_s.size());
  EXPECT_NE(error_of("[motor]\ninertia = 1\n").find("motor.inertia"), std::string::npos);
  EXPECT_NE(error_of("[power]\nstep_times_s = [10.0, 5.0, 20.0, 30.0]\n").find("power.step_times_s[1] = 5"),
            std::string::npos);
  EXPECT_NE(error_of("[power]\nlevels_W = [1.0]\n").find("power.levels_W has 1 entries"), std::string::npos);
  EXPECT_NE(
      error_of("[throttle]\npulse_width_us = [100.0, 900.0]\n").find("throttle.pulse_width_us[1] = 900"),
      std::string::npos);
  EXPECT_NE(error_of("[motor]\nmax_torque_Nm = -1\n").find("motor.max_torque_Nm"), std::string::npos);
}

TEST(MotorAssistedTrikeConfig, TheKeyTableOfTheDocsIsGenerated) {
  EXPECT_EQ(config::check_generated_docs("docs/motor-assisted-trike.md", "motor-assisted-trike-session-keys",
                                         motor_assisted_trike_config_keys_markdown()),
            "");
}

TEST(MotorAssistedTrikeConfig, Schedules) {
  // by hand: the throttle's three settings over 45 s, 15 s each; the load x1.5 from 175 s
  const MotorAssistedTrikeConfig c = load_motor_assisted_trike_config("examples/motor_assisted_trike.toml");
  const runtime::StepSchedule th = c.throttle_schedule();
  EXPECT_EQ(th.value_at(1.0), 200.0);
  EXPECT_EQ(th.value_at(16.0), 300.0);
  EXPECT_EQ(th.value_at(44.0), 250.0);
  EXPECT_EQ(c.resistance_factor().value_at(100.0), 1.0);
  EXPECT_EQ(c.resistance_factor().value_at(200.0), 1.5);
  EXPECT_EQ(c.power_reference().value_at(5.0), 0.0);
  EXPECT_EQ(c.power_reference().value_at(100.0), 14.0);
}

// The example session on the virtual rider S1, against the acceptance criteria of
// docs/motor-assisted-trike.md: the cadence holds while the rider's power follows its
// reference, the motor makes up the rest (it takes the load step), 0 W means no stimulation.
TEST(MotorAssistedTrike, ExampleSessionOnTheVirtualTrike) {
  const MotorAssistedTrikeConfig c = load_motor_assisted_trike_config("examples/motor_assisted_trike.toml");
  const MotorAssistedTrikeResult r =
      run_motor_assisted_trike(c, fesctl::test::fresh_output_dir("motor_assisted_trike_example").string());
  ASSERT_TRUE(r.throttle_run.has_value());
  EXPECT_TRUE(r.throttle_run->completed);
  EXPECT_TRUE(r.power_run.completed);
  // throttle: more pulse width, more rider power, less motor power; the cadence holds
  ASSERT_EQ(r.throttle.size(), 3u);
  EXPECT_GT(r.throttle[1].rider_power_W, r.throttle[0].rider_power_W + 3.0);
  EXPECT_LT(r.throttle[1].motor_power_W, r.throttle[0].motor_power_W - 3.0);
  for (const TrikeThrottleSetting& s : r.throttle) EXPECT_NEAR(s.cadence_mean_rpm, 40.0, 0.5);
  // the power loop's threshold from the throttle's static curve, near the rider's
  EXPECT_EQ(r.threshold_source, "throttle");
  EXPECT_NEAR(r.threshold_us, r.threshold_us_true, 0.15 * r.threshold_us_true);
  // cadence held by the motor
  EXPECT_NEAR(r.cadence.mean_rpm, 40.0, 0.1);
  EXPECT_LT(r.cadence.rms_error_rpm, 2.0);
  // the rider's power on every settled plateau within 1 W of its reference (rms 1.5 W)
  ASSERT_EQ(r.rider_power.plateaus.size(), 5u);
  for (const TrikePowerPlateau& p : r.rider_power.plateaus) {
    EXPECT_NEAR(p.mean_W, p.reference_W, 1.0) << p.from_s;
    EXPECT_LT(p.rms_error_W, 1.5) << p.from_s;
  }
  // the load step (plateaus 3 and 4: same W_r): the motor takes it, the rider's share stays
  const TrikePowerPlateau &before = r.rider_power.plateaus[2], &after = r.rider_power.plateaus[3];
  EXPECT_EQ(before.reference_W, after.reference_W);
  EXPECT_GT(after.motor_power_W, before.motor_power_W + 2.0);
  EXPECT_NEAR(after.mean_W, before.mean_W, 1.0);
  // 0 W: the stimulation is off, the rider contributes nothing
  const TrikePowerPlateau& zero = r.rider_power.plateaus.back();
  EXPECT_EQ(zero.reference_W, 0.0);
  EXPECT_LT(std::abs(zero.mean_W), 0.1);
  EXPECT_EQ(zero.pulse_width_us, 0.0);
  EXPECT_GT(r.off_revolutions, 0u);
  const nlohmann::json j = r.to_json();
  for (const char* key : {"mean_rpm", "rms_error_rpm"}) EXPECT_TRUE(j["cadence"].contains(key)) << key;
  EXPECT_TRUE(j["rider_power"]["plateaus"][0].contains("reference_W"));
  EXPECT_TRUE(j["rider_power"]["plateaus"][0].contains("mean_W"));
  EXPECT_TRUE(j["rider_power"]["plateaus"][0].contains("rms_error_W"));
  EXPECT_TRUE(j.contains("motor_power_W"));
}

}  // namespace
}  // namespace fesctl::sessions
