#include "fesctl/sessions/isotonic_config.hpp"

#include <gtest/gtest.h>

namespace fesctl::sessions {
namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_isotonic_config(text, "test.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(IsotonicConfig, DefaultsAreTheSeedValues) {
  const IsotonicConfig c = parse_isotonic_config("subject = \"S1\"\n", "test.toml");
  EXPECT_EQ(c.subject, "S1");
  EXPECT_DOUBLE_EQ(c.Ts_s(), 0.05);            // 20 Hz, seed 000 §2.3
  EXPECT_DOUBLE_EQ(c.design.rho, 0.1);         // seed 000 Table 2
  EXPECT_DOUBLE_EQ(c.design.t_obs_s, 1.0);
  EXPECT_DOUBLE_EQ(c.design.t_rF_s, 2.0);
  EXPECT_DOUBLE_EQ(c.design.sd_cadence_rpm, 50.0);
  EXPECT_TRUE(c.stimulation.channels.empty());  // the subject's own pattern
  const std::vector<ChannelSetting> t61 = table_6_1_channels();  // thesis Table 6.1
  ASSERT_EQ(t61.size(), 6u);
  EXPECT_EQ(t61[5].muscle, "left_gluteus");
  EXPECT_DOUBLE_EQ(t61[5].start_deg, 270.0);
  EXPECT_DOUBLE_EQ(t61[0].current_mA, 90.0);
  EXPECT_FALSE(c.nominal_resistance.has_value());
  EXPECT_DOUBLE_EQ(c.stimulation.latency_ms, 150.0);
  EXPECT_TRUE(c.compare_without_sd);
}

TEST(IsotonicConfig, ReadsEverySection) {
  const IsotonicConfig c = parse_isotonic_config(R"(
subject = "S2"
seed = 7
[stimulation]
frequency_Hz = 25
[[stimulation.channel]]
muscle = "rq"
start_deg = 50
stop_deg = 150.5
current_mA = 60
[prbs]
duration_s = 60
mean_us = 200
[design]
rho = 0.5
[ct]
initial_rpm = 40
steps = [[10, 60], [20.5, 45]]
duration_s = 30
[dr]
reference_rpm = 55
steps = [[5, 2.0]]
)", "t.toml");
  EXPECT_EQ(c.subject, "S2");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_DOUBLE_EQ(c.Ts_s(), 0.04);
  ASSERT_EQ(c.stimulation.channels.size(), 1u);
  EXPECT_DOUBLE_EQ(c.stimulation.channels[0].stop_deg, 150.5);
  EXPECT_DOUBLE_EQ(c.prbs.mean_us, 200.0);
  EXPECT_DOUBLE_EQ(c.design.rho, 0.5);
  EXPECT_DOUBLE_EQ(c.ct.reference_rpm.value_at(0.0), 40.0);
  EXPECT_DOUBLE_EQ(c.ct.reference_rpm.value_at(21.0), 45.0);
  EXPECT_DOUBLE_EQ(c.dr.resistance.value_at(6.0), 2.0);
  EXPECT_DOUBLE_EQ(c.dr.reference_rpm, 55.0);
}

TEST(IsotonicConfig, UnknownKeysAreRejectedByName) {
  EXPECT_NE(error_of("subject = \"S1\"\n[design]\nrhoo = 0.1\n").find("unknown key design.rhoo"), std::string::npos);
  EXPECT_NE(error_of("subject = \"S1\"\ncolour = 1\n").find("unknown key colour"), std::string::npos);
  EXPECT_NE(error_of("subject = \"S1\"\n[[stimulation.channel]]\nmuscle=\"a\"\nstart_deg=1\nstop_deg=2\ncurrent_mA=3\nwidth=4\n")
                .find("unknown key stimulation.channel[0].width"),
            std::string::npos);
  EXPECT_NE(error_of("subject = \"S1\"\n[sim]\nx=1\n").find("unknown key sim"), std::string::npos);
  // a misspelt subject is reported as the unknown key it is
  EXPECT_NE(error_of("subjekt = \"S1\"\n").find("unknown key subjekt"), std::string::npos);
}

TEST(IsotonicConfig, MissingSubjectIsRejected) {
  EXPECT_NE(error_of("[design]\nrho = 0.1\n").find("subject is missing"), std::string::npos);
  EXPECT_NE(error_of("subject = \"\"\n").find("subject is missing"), std::string::npos);
  EXPECT_NE(error_of("subject = 1\n").find("subject = 1: must be a string"), std::string::npos);
}

TEST(IsotonicConfig, ImpossibleValuesAreRejectedByName) {
  const std::string s = "subject = \"S1\"\n";
  EXPECT_NE(error_of(s + "[design]\nrho = -1\n").find("design.rho = -1"), std::string::npos);
  EXPECT_NE(error_of(s + "[design]\nt_rF_s = 0\n").find("design.t_rF_s = 0"), std::string::npos);
  EXPECT_NE(error_of(s + "[prbs]\nmean_us = 470\n").find("prbs.mean_us = 470"), std::string::npos);
  EXPECT_NE(error_of(s + "[prbs]\nduration_s = \"long\"\n").find("prbs.duration_s = 'long': must be a number"),
            std::string::npos);
  EXPECT_NE(error_of(s + "[stimulation]\nfrequency_Hz = 200\n").find("stimulation.frequency_Hz = 200"), std::string::npos);
  EXPECT_NE(error_of(s + "[[stimulation.channel]]\nmuscle=\"a\"\nstart_deg=10\nstop_deg=20\ncurrent_mA=130\n")
                .find("stimulation.channel[0].current_mA = 130"),
            std::string::npos);
  EXPECT_NE(error_of(s + "[[stimulation.channel]]\nmuscle=\"a\"\nstart_deg=400\nstop_deg=20\ncurrent_mA=30\n")
                .find("stimulation.channel[0].start_deg = 400"),
            std::string::npos);
  EXPECT_NE(error_of(s + "[[stimulation.channel]]\nmuscle=\"a\"\nstop_deg=20\ncurrent_mA=30\n")
                .find("stimulation.channel[0].start_deg is missing"),
            std::string::npos);
  EXPECT_NE(error_of(s + "[ct]\nsteps = [[10, 150]]\n").find("ct.reference.steps[0] value = 150"), std::string::npos);
  EXPECT_NE(error_of(s + "[ct]\nsteps = [[10, 50], [5, 60]]\n").find("ct.steps"), std::string::npos);
  EXPECT_NE(error_of(s + "[ct]\nsteps = [[10]]\n").find("ct.steps"), std::string::npos);
  EXPECT_NE(error_of(s + "[ct]\nduration_s = 30\nsteps = [[40, 50]]\n").find("ct.reference.steps[0] time = 40"),
            std::string::npos);
  EXPECT_NE(error_of(s + "[dr]\nreference_rpm = 120\n").find("dr.reference_rpm = 120"), std::string::npos);
  EXPECT_NE(error_of(s + "[safety]\nmax_cadence_rpm = 1\n").find("max_cadence_rpm = 1"), std::string::npos);
  EXPECT_NE(error_of(s + "seed = -3\n").find("seed = -3"), std::string::npos);
  EXPECT_NE(error_of(s + "nominal_resistance = 0\n").find("nominal_resistance = 0"), std::string::npos);
  EXPECT_NE(error_of(s + "spin_up_timeout_s = 0\n").find("spin_up_timeout_s = 0"), std::string::npos);
  EXPECT_NE(error_of(s + "[design\n").find("TOML syntax error"), std::string::npos);
  // the file name and line travel with the message
  EXPECT_NE(error_of(s + "\n\n[design]\nrho = \"x\"\n").find("test.toml:5"), std::string::npos);
}

TEST(IsotonicConfig, TheShippedExampleIsValid) {
  const IsotonicConfig c = load_isotonic_config("examples/isotonic_cadence.toml");
  EXPECT_EQ(c.subject, "S1");
  EXPECT_EQ(load_isotonic_config("examples/isotonic_cadence_s2.toml").subject, "S2");
  EXPECT_THROW(load_isotonic_config("examples/does_not_exist.toml"), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::sessions
