#include "fesctl/sessions/isotonic/isotonic_config.hpp"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/toml_reader.hpp"
#include "fesctl/sessions/common/file_echo_test_support.hpp"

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
muscle = "right_quadriceps"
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
)",
                                                 "t.toml");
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
  EXPECT_NE(error_of("subject = "
                     "\"S1\"\n[[stimulation.channel]]\nmuscle=\"right_quadriceps\"\nstart_deg=1\nstop_deg="
                     "2\ncurrent_mA=3\nwidth=4\n")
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
  EXPECT_NE(
      error_of(
          s +
          "[[stimulation.channel]]\nmuscle=\"right_quadriceps\"\nstart_deg=10\nstop_deg=20\ncurrent_mA=130\n")
          .find("stimulation.channel[0].current_mA = 130"),
      std::string::npos);
  EXPECT_NE(
      error_of(
          s +
          "[[stimulation.channel]]\nmuscle=\"right_quadriceps\"\nstart_deg=400\nstop_deg=20\ncurrent_mA=30\n")
          .find("stimulation.channel[0].start_deg = 400"),
      std::string::npos);
  EXPECT_NE(error_of(s + "[[stimulation.channel]]\nmuscle=\"right_quadriceps\"\nstop_deg=20\ncurrent_mA=30\n")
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

std::vector<std::string> example_files(const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator("examples")) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && e.path().extension() == ".toml") out.push_back(e.path().string());
  }
  return out;
}

// format -> parse -> format is a fixed point, the echo equals the one of the file read, and
// every value written in the file appears unchanged in the echo (walked with toml++).
TEST(IsotonicConfig, ExamplesRoundTripThroughTheWriterAndTheEcho) {
  const std::vector<std::string> files = example_files("isotonic_cadence");
  ASSERT_GE(files.size(), 2u);  // isotonic_cadence.toml, isotonic_cadence_s2.toml
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const IsotonicConfig c = load_isotonic_config(path);
    const std::string text = format_isotonic_config(c);
    const IsotonicConfig back = parse_isotonic_config(text, "written.toml");
    EXPECT_EQ(format_isotonic_config(back), text);
    EXPECT_EQ(isotonic_config_to_json(back), isotonic_config_to_json(c));
    EXPECT_EQ(back.ct.reference_rpm.steps().size(), c.ct.reference_rpm.steps().size());
    EXPECT_EQ(back.dr.resistance.value_at(1e9), c.dr.resistance.value_at(1e9));
    testing::expect_file_values_echoed(config::parse_toml_file(path), isotonic_config_to_json(c), "");
  }
}

TEST(IsotonicConfig, EchoLeavesAnAbsentNominalResistanceOut) {
  IsotonicConfig c = parse_isotonic_config("subject = \"S1\"\n", "t.toml");
  EXPECT_FALSE(isotonic_config_to_json(c).contains("nominal_resistance"));
  c = parse_isotonic_config("subject = \"S1\"\nnominal_resistance = 2.5\n", "t.toml");
  ASSERT_TRUE(c.nominal_resistance.has_value());
  EXPECT_DOUBLE_EQ(*c.nominal_resistance, 2.5);
  EXPECT_EQ(isotonic_config_to_json(c).at("nominal_resistance"), 2.5);
  EXPECT_EQ(parse_isotonic_config(format_isotonic_config(c), "w.toml").nominal_resistance.value_or(0.0), 2.5);
}

// The messages name file, line, full key, value and the violated bound (config/option.hpp).
TEST(IsotonicConfig, BoundViolationsNameKeyAndBound) {
  const std::string s = "subject = \"S1\"\n";
  EXPECT_EQ(error_of(s + "[prbs]\nregister_bits = 17\n"),
            "test.toml:3: prbs.register_bits = 17: above the largest allowed value 16 (allowed [3, 16])");
  EXPECT_EQ(error_of(s + "[identification]\nmax_delay = 0\n"),
            "test.toml:3: identification.max_delay = 0: below the smallest allowed value 1 (allowed [1, 40])");
  EXPECT_EQ(error_of(s + "[design]\nmin_phase_margin_deg = 90\n"),
            "test.toml:3: design.min_phase_margin_deg = 90: must be less than 90 (allowed [0, 90))");
  EXPECT_EQ(error_of(s + "[stimulation]\nlatency_ms = 501\n"),
            "test.toml:3: stimulation.latency_ms = 501: above the largest allowed value 500 (allowed [0, 500])");
  EXPECT_EQ(error_of(s + "[safety]\nmax_current_mA = 151\n"),
            "test.toml:3: safety.max_current_mA = 151: above the largest allowed value 150 (allowed (0, 150])");
  EXPECT_EQ(error_of(s + "[[stimulation.channel]]\nmuscle=\"right_quadriceps\"\nstart_deg=10\nstop_deg="
                         "360\ncurrent_mA=30\n"),
            "test.toml:5: stimulation.channel[0].stop_deg = 360: must be less than 360 (allowed [0, 360))");
  EXPECT_EQ(
      error_of(s + "[dr]\ninitial_resistance = -1\n"),
      "test.toml:3: dr.initial_resistance = -1: below the smallest allowed value 0 (allowed [0, 1000000])");
  // the same declared bounds check a configuration built in code (no file, no line)
  IsotonicConfig c;
  c.subject = "S1";
  c.design.rho = 0.0;
  try {
    c.validate();
    ADD_FAILURE() << "rho = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "design.rho = 0: must be greater than 0 (allowed (0, 1e12])");
  }
}

TEST(IsotonicConfig, TheKeyTableOfTheDocsIsGenerated) {
  const std::string table = isotonic_config_keys_markdown();
  EXPECT_NE(table.find("| `ct.steps` |"), std::string::npos) << table;
  EXPECT_NE(table.find("| `stimulation.channel[].current_mA` |"), std::string::npos) << table;
  EXPECT_EQ(config::check_generated_docs("docs/sessions.md", "isotonic-session-keys", table), "");
}

}  // namespace
}  // namespace fesctl::sessions
