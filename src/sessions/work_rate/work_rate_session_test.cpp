#include "fesctl/sessions/work_rate/work_rate_session.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace fesctl::sessions {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_work_rate_config(text, "t.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(WorkRateConfig, ReadsTheExampleAndRejectsBadKeysNamingThem) {
  const WorkRateConfig c = load_work_rate_config("examples/work_rate.toml");
  EXPECT_DOUBLE_EQ(c.cadence_rpm, 40.0);
  EXPECT_DOUBLE_EQ(c.revolution_s(), 1.5);  // T_s^omega = 1/omega_r, omega_r = 2/3 rev/s
  ASSERT_EQ(c.test_wrt.forgetting_factors.size(), 2u);
  EXPECT_NE(error_of("[test_wrt]\nforgeting = 1\n").find("test_wrt.forgeting"), std::string::npos);
  EXPECT_NE(error_of("[test_wrt]\nstep_times_s = [10.0, 5.0]\n").find("test_wrt.step_times_s[1] = 5"),
            std::string::npos);
  EXPECT_NE(error_of("[test_wrt]\nforgetting_factors = [1.2]\n").find("test_wrt.forgetting_factors[0] = 1.2"),
            std::string::npos);
  EXPECT_NE(error_of("[test_t]\nmax_us = 900\n").find("test_t.max_us = 900"), std::string::npos);
}

TEST(WorkRateConfig, TorqueReferenceUsesRadiansPerSecond) {
  // (6.3) by hand: 10.2 W / (40 * 2 pi / 60 rad/s) = 2.4351 N m (with rev/s it would be 15.3)
  const WorkRateConfig c = load_work_rate_config("examples/work_rate.toml");
  EXPECT_NEAR(c.test_wrt.work_rate_W / (c.cadence_rpm * 2.0 * std::numbers::pi / 60.0), 2.4351, 5e-5);
  const runtime::StepSchedule w = c.work_rate_reference();
  EXPECT_EQ(w.value_at(10.0), 0.0);
  EXPECT_EQ(w.value_at(20.0), 10.2);
  EXPECT_EQ(w.value_at(70.0), 0.0);
}

TEST(WorkRate, SettledTimeIsWhereTheValuesStayInTheBand) {
  // by hand: final 1.0, band 0.1; the last value outside is 1.2 at t = 2
  const std::vector<double> t{0, 1, 2, 3, 4, 5}, v{3.0, 0.5, 1.2, 0.95, 1.05, 1.0};
  ASSERT_TRUE(settled_time(t, v, 0.1).has_value());
  EXPECT_DOUBLE_EQ(*settled_time(t, v, 0.1), 3.0);
  EXPECT_FALSE(settled_time({}, {}, 0.1).has_value());
}

// The whole example session (about 2 s): Test P, Test T, Test WRT for lambda 0.95 and 0.98 and
// the isotonic comparison on the virtual rider S1, against the acceptance criteria of docs/work-rate.md. The
// threshold of Test T comes out 14.8 % above the rider's (docs/work-rate.md says why): the
// criterion's 15 % bound.
TEST(WorkRate, ExampleSessionOnTheVirtualRider) {
  const WorkRateConfig c = load_work_rate_config("examples/work_rate.toml");
  const WorkRateResult r = run_work_rate(c);
  ASSERT_TRUE(r.test_t.found);
  EXPECT_NEAR(r.test_t.threshold_us, r.test_t.threshold_us_true, 0.15 * r.test_t.threshold_us_true);
  EXPECT_GT(r.test_p.passive_power_W, 0.0);  // turning the legs costs power
  ASSERT_EQ(r.test_wrt.size(), 2u);
  for (const WorkRateWrtResult& w : r.test_wrt) {
    EXPECT_TRUE(w.completed);
    ASSERT_TRUE(w.gain_estimate_settled_s.has_value());
    EXPECT_LT(*w.gain_estimate_settled_s, 60.0);                    // "within about 50 s"
    EXPECT_LT(w.tracking_rms_error_W, 1.0);                         // after settling, against H_r r
    EXPECT_GE(w.pulse_width_min_us, r.test_t.threshold_us - 1e-9);  // within [u_thr, u_max]
    EXPECT_LE(w.pulse_width_max_us, c.loop.max_pulse_width_us);
    EXPECT_LT(w.max_pulse_width_change_us, 40.0);  // smooth: no revolution-to-revolution jumps
    EXPECT_GT(w.pulse_width_last_high_us, w.pulse_width_first_high_us + 10.0);  // fatigue compensated
    EXPECT_NEAR(w.work_rate_last_high_W, c.test_wrt.work_rate_W, 1.0);
    // 0 W isokinetically: the stimulation is off, the motor alone turns the legs; criterion:
    // every 0 W plateau's mean rider power (true) within 0.1 W of 0
    EXPECT_LT(std::abs(w.zero_plateau_work_rate_W), 0.1);
    EXPECT_LT(w.min_work_rate_W, 0.1);
    EXPECT_GT(w.off_revolutions, 0u);
  }
  ASSERT_TRUE(r.isotonic.has_value());
  EXPECT_GT(r.isotonic->min_work_rate_W, 5.0);  // not isotonically
  const nlohmann::json j = r.to_json();
  for (const char* key : {"gain_estimate_settled_s", "tracking_rms_error_W", "pulse_width_us",
                          "min_work_rate_W", "zero_plateau_work_rate_W"})
    EXPECT_TRUE(j["test_wrt"].contains(key)) << key;
  EXPECT_TRUE(j["test_wrt"]["pulse_width_us"].contains("min"));
  EXPECT_TRUE(j["test_t"].contains("threshold_us_true"));
  EXPECT_TRUE(j["isotonic"].contains("min_work_rate_W"));
}

}  // namespace
}  // namespace fesctl::sessions
