#include "fesctl/sessions/ergometer_training/ergometer_training_session.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "fesctl/config/docs_archive.hpp"
#include "test_output_dir.hpp"

namespace fesctl::sessions {
namespace {

TEST(ErgometerTrainingConfig, TheKeyTablesOfTheDocsAreGenerated) {
  EXPECT_EQ(config::check_generated_docs("docs/sessions.md", "ergometer-isokinetic-session-keys",
                                         isokinetic_config_keys_markdown()),
            "");
  EXPECT_EQ(config::check_generated_docs("docs/sessions.md", "ergometer-isotonic-session-keys",
                                         isotonic_ergometer_config_keys_markdown()),
            "");
}

TEST(ErgometerTrainingConfig, RejectsBadValuesNamingTheKey) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_isokinetic_config(text, "t.toml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error_of("passive_s = 40\nduration_s = 30\n").find("duration_s = 30"), std::string::npos);
  EXPECT_NE(error_of("cadence = 40\n").find("cadence"), std::string::npos);
  try {
    parse_isotonic_ergometer_config("resisting_moment_steps = [[50.0, 1.0]]\nduration_s = 40\n", "t.toml");
    ADD_FAILURE() << "a step after the end accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resisting_moment_steps[0] time = 50"), std::string::npos)
        << e.what();
  }
}

TEST(ErgometerTrainingSession, IsokineticBuiltInControllerVariesSeveralRpmUnderFes) {
  // shortened: 12 s passive, 13 s stimulated (evaluated from 15 s); about 0.2 s here
  IsokineticConfig c =
      parse_isokinetic_config("passive_s = 12\nduration_s = 25\nsettle_s = 3\n", "short.toml");
  const IsokineticResult r = run_isokinetic(c);
  ASSERT_TRUE(r.completed) << r.stop_reason;
  EXPECT_GT(r.cadence_variation_rpm, 3.0);  // thesis Fig. 5.21: about 8 rpm
  EXPECT_NEAR(r.mean_cadence_rpm, 40.0, 3.0);
  // (5.29) against the rider's own muscle torque (the simulation's truth): same sign and
  // within 25 % on the mean
  EXPECT_GT(r.active_torque_true_Nm, 0.5);
  EXPECT_NEAR(r.active_torque_Nm, r.active_torque_true_Nm, 0.25 * r.active_torque_true_Nm);
  // the passive phase already varies (the legs' gravity against the built-in controller's
  // bandwidth), stimulation adds to it
  EXPECT_GT(r.passive_cadence_variation_rpm, 1.0);
}

TEST(ErgometerTrainingSession, Table56MapsIntoTheVirtualRigWithItsStatedOffset) {
  // Table 5.6 by hand, in degrees (start, stop in the cycling direction), plus the offset;
  // 360 is 0 and 240-5 wraps.
  const auto deg = [](double rad) { return rad * 180.0 / std::numbers::pi; };
  struct Expected {
    const char* name;
    double start_deg, stop_deg;
  };
  for (const double offset : {0.0, 30.0}) {
    const stim::PatternSettings p = table_5_6_pattern("S1", offset);
    ASSERT_EQ(p.channels.size(), 4u);
    for (const Expected& e : {Expected{"right_quadriceps", 60, 185}, Expected{"left_quadriceps", 240, 5},
                              Expected{"right_hamstrings", 210, 0}, Expected{"left_hamstrings", 30, 180}}) {
      const auto c = std::find_if(p.channels.begin(), p.channels.end(),
                                  [&](const stim::ChannelSettings& ch) { return ch.name == e.name; });
      ASSERT_NE(c, p.channels.end()) << e.name;
      EXPECT_NEAR(deg(c->start_rad), std::fmod(e.start_deg + offset, 360.0), 1e-9) << e.name;
      EXPECT_NEAR(deg(c->stop_rad), std::fmod(e.stop_deg + offset, 360.0), 1e-9) << e.name;
      EXPECT_DOUBLE_EQ(c->latency_s, 0.150);  // Table 5.6: 150 ms
    }
  }
  // the same channels and currents as the subject's own pattern
  const stim::PatternSettings own =
      ergometer_pattern("S1", {stim::MuscleGroup::quadriceps, stim::MuscleGroup::hamstrings});
  const stim::PatternSettings t56 = table_5_6_pattern("S1");
  for (std::size_t i = 0; i < own.channels.size(); ++i) {
    EXPECT_EQ(t56.channels[i].channel, own.channels[i].channel);
    EXPECT_EQ(t56.channels[i].current_mA, own.channels[i].current_mA);
  }
  // the isokinetic session runs on it: the rider's muscles still drive the crank
  IsokineticConfig c = parse_isokinetic_config(
      "passive_s = 12\nduration_s = 25\nsettle_s = 3\npattern = \"table_5_6\"\n", "short.toml");
  const IsokineticResult r = run_isokinetic(c);
  ASSERT_TRUE(r.completed) << r.stop_reason;
  EXPECT_GT(r.active_torque_true_Nm, 0.5);
}

TEST(ErgometerTrainingSession, IsotonicCadenceFallsWhenTheMotorSupportsLess) {
  // m_R 1.7 -> 1.0 N m (5.32): less support, lower cadence at the same intensity (Fig. 5.22)
  IsotonicErgometerConfig c = parse_isotonic_ergometer_config(
      "duration_s = 30\nresisting_moment_steps = [[15.0, 1.0]]\nsettle_s = 6\n", "short.toml");
  const IsotonicErgometerResult r = run_isotonic_ergometer(c);
  ASSERT_TRUE(r.completed) << r.stop_reason;
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_GT(r.steps[0].mean_cadence_before_rpm, r.steps[0].mean_cadence_after_rpm + 5.0);
  EXPECT_GT(r.steps[0].mean_cadence_after_rpm, c.base_cadence_rpm);  // the rider still pedals above omega_b
}

TEST(ErgometerTrainingSession, RefusesHardwareDevices) {
  for (const SessionDefinition& d : {ergometer_isokinetic_session(), ergometer_isotonic_session()}) {
    SessionRequest request;
    request.config_path = d.name == "ergometer-isokinetic" ? "examples/ergometer_isokinetic.toml"
                                                           : "examples/ergometer_isotonic.toml";
    request.out_dir = fesctl::test::fresh_output_dir("training_hw").string();
    request.devices = "rehastim2:/dev/null";
    EXPECT_THROW(d.run(request), std::invalid_argument) << d.name;
  }
}

}  // namespace
}  // namespace fesctl::sessions
