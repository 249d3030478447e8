#include "fesctl/stim/pattern_file.hpp"

#include <gtest/gtest.h>

#include "fesctl/config/docs_archive.hpp"
#include "fesctl/stim/crank_angle.hpp"

#include <nlohmann/json.hpp>

namespace fesctl::stim {
namespace {

TEST(PatternFile, ShippedTable6_1MatchesTheThesis) {
  const PatternSettings p = load_pattern_file("examples/patterns/table_6_1_s1.toml");
  ASSERT_EQ(p.channels.size(), 6u);
  // Thesis Table 6.1 (S1): right quadriceps 55-155 deg at 90 mA, ..., left gluteus 270-0 at 80 mA.
  EXPECT_EQ(p.channels[0].name, "right_quadriceps");
  EXPECT_EQ(p.channels[0].muscle, MuscleGroup::quadriceps);
  EXPECT_EQ(p.channels[0].side, Side::right);
  EXPECT_NEAR(rad_to_deg(p.channels[0].start_rad), 55.0, 1e-12);
  EXPECT_NEAR(rad_to_deg(p.channels[0].stop_rad), 155.0, 1e-12);
  EXPECT_EQ(p.channels[0].current_mA, 90.0);
  EXPECT_NEAR(p.channels[0].latency_s, 0.150, 1e-15);
  EXPECT_EQ(p.channels[5].name, "left_gluteus");
  EXPECT_EQ(p.channels[5].current_mA, 80.0);
  EXPECT_NEAR(rad_to_deg(p.channels[5].start_rad), 270.0, 1e-12);
  EXPECT_EQ(p.channels[5].stop_rad, 0.0);
  EXPECT_NEAR(p.decision_period_s, 0.05, 1e-15);
}

TEST(PatternFile, ShippedTable5_6ChecksEvery5ms) {
  const PatternSettings p = load_pattern_file("examples/patterns/table_5_6_ergometer.toml");
  ASSERT_EQ(p.channels.size(), 4u);
  EXPECT_NEAR(p.stimulation_period_s(), 0.05, 1e-15);
  EXPECT_NEAR(rad_to_deg(p.channels[1].stop_rad), 5.0, 1e-12);
  EXPECT_EQ(p.channels[3].current_mA, 35.0);
  EXPECT_EQ(p.channels[3].muscle, MuscleGroup::hamstrings);
}

TEST(PatternFile, FormatRoundTrip) {
  PatternSettings p = load_pattern_file("examples/patterns/table_6_1_s1.toml");
  p.onset_ramp_pulses = 2;
  p.channels[2].mode = PulseMode::doublet;
  p.channels[2].limits.max_pulse_width_us = 333.0;
  const PatternSettings q = parse_pattern(format_pattern(p), "round trip");
  ASSERT_EQ(q.channels.size(), p.channels.size());
  EXPECT_EQ(q.onset_ramp_pulses, 2);
  for (std::size_t i = 0; i < p.channels.size(); ++i) {
    EXPECT_EQ(q.channels[i].name, p.channels[i].name);
    EXPECT_EQ(q.channels[i].channel, p.channels[i].channel);
    EXPECT_NEAR(q.channels[i].start_rad, p.channels[i].start_rad, 1e-10);
    EXPECT_NEAR(q.channels[i].stop_rad, p.channels[i].stop_rad, 1e-10);
    EXPECT_EQ(q.channels[i].current_mA, p.channels[i].current_mA);
    EXPECT_EQ(q.channels[i].mode, p.channels[i].mode);
    EXPECT_EQ(q.channels[i].limits.max_pulse_width_us, p.channels[i].limits.max_pulse_width_us);
  }
}

TEST(PatternFile, ErrorsNameTheKey) {
  auto message = [](const std::string& text) {
    try {
      parse_pattern(text, "t.toml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("[[channel]]\nname='right_quadriceps'\nstart_deg=1\ncurrent_mA=3\n").find("t.toml: channel[0].stop_deg is missing"),
            std::string::npos);
  EXPECT_NE(message("decision_period_ms = 50\ndecison = 1\n").find("t.toml:2: unknown key decison"), std::string::npos);
  EXPECT_NE(message("[[channel]]\nname='right_quadriceps'\nstart_deg='a'\nstop_deg=2\ncurrent_mA=3\n")
                .find("t.toml:3: channel[0].start_deg = 'a': must be a number"),
            std::string::npos);
  EXPECT_NE(message("[[channel]]\nname='right_quadriceps'\nstart_deg=1\nstop_deg=2\ncurrent_mA=3\nmode='quad'\n")
                .find("t.toml:6: channel[0].mode = 'quad': must be one of \"single\", \"doublet\", \"triplet\""),
            std::string::npos);
  EXPECT_NE(message("[[channel]]\nname='right_quadriceps'\nstart_deg=1\nstop_deg=2\ncurrent_mA=3\nside='up'\n")
                .find("t.toml:6: channel[0].side = 'up': must be one of \"right\", \"left\""),
            std::string::npos);
  EXPECT_NE(message("[[channel]]\nname='right_quadriceps'\nstart_deg=1\nstop_deg=2\ncurrent_mA=300\n")
                .find("channel[0].current_mA = 300"),
            std::string::npos);
  EXPECT_NE(message("x = [").find("t.toml:1"), std::string::npos);
  EXPECT_THROW(load_pattern_file("no/such/file.toml"), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::stim

namespace fesctl::stim {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_pattern(text, "t.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

// Property over the shipped patterns: read -> write -> read gives the same settings
// (degrees and ms written to 12 digits read back to the same doubles) and the same text.
TEST(PatternFile, RoundTripOverTheExamples) {
  for (const char* path : {"examples/patterns/table_6_1_s1.toml", "examples/patterns/table_5_6_ergometer.toml"}) {
    const PatternSettings first = load_pattern_file(path);
    const std::string text = format_pattern(first);
    const PatternSettings second = parse_pattern(text, "written.toml");
    EXPECT_EQ(pattern_to_json(second), pattern_to_json(first)) << path;
    ASSERT_EQ(second.channels.size(), first.channels.size());
    for (std::size_t i = 0; i < first.channels.size(); ++i) {
      EXPECT_EQ(second.channels[i].start_rad, first.channels[i].start_rad) << path << " channel " << i;
      EXPECT_EQ(second.channels[i].stop_rad, first.channels[i].stop_rad);
      EXPECT_EQ(second.channels[i].latency_s, first.channels[i].latency_s);
    }
    EXPECT_EQ(second.decision_period_s, first.decision_period_s);
    EXPECT_EQ(format_pattern(second), text) << path;
  }
}

const char* kChannel = "[[channel]]\nname = 'right_quadriceps'\nstart_deg = 55\nstop_deg = 155\ncurrent_mA = 90\n";

TEST(PatternFile, AnglesOutsideACircleAndEmptyIntervalsAreRefused) {
  EXPECT_EQ(error_of("[[channel]]\nname = 'right_quadriceps'\nstart_deg = 1000\nstop_deg = 10\ncurrent_mA = 9\n"),
            "t.toml:3: channel[0].start_deg = 1000: above the largest allowed value 360 (allowed [0, 360])");
  EXPECT_NE(error_of("[[channel]]\nname = 'right_quadriceps'\nstart_deg = 10\nstop_deg = 10\ncurrent_mA = 9\n")
                .find("'right_quadriceps' stop_deg equals start_deg (an empty interval)"),
            std::string::npos);
  EXPECT_EQ(error_of("decision_period_ms = inf\n"), "t.toml:1: decision_period_ms = inf: must be finite");
  EXPECT_EQ(error_of("stimulation_period_decisions = 4294967297\n"),
            "t.toml:1: stimulation_period_decisions = 4294967297: must be an integer in [-2147483648, 2147483647]");
}

TEST(PatternFile, UnknownMuscleNamesAndTwoChannelsForOneMuscleAreRefused) {
  EXPECT_EQ(error_of("[[channel]]\nname = 'rigth_quadriceps'\nstart_deg = 55\nstop_deg = 155\ncurrent_mA = 90\n"),
            "t.toml: channel[0].side: not given, and name = \"rigth_quadriceps\": names no side (right, left); give the side");
  EXPECT_EQ(error_of("[[channel]]\nname = 'right_biceps'\nstart_deg = 55\nstop_deg = 155\ncurrent_mA = 90\n"),
            "t.toml: channel[0].muscle: not given, and name = \"right_biceps\": names no muscle group (quadriceps, "
            "hamstrings, gluteus); give the group");
  // Given explicitly, any name is accepted.
  EXPECT_EQ(error_of("[[channel]]\nname = 'x'\nmuscle = 'other'\nside = 'left'\nstart_deg = 5\nstop_deg = 15\ncurrent_mA = 9\n"),
            "no error");
  EXPECT_NE(error_of(std::string(kChannel) + kChannel).find("'right_quadriceps' muscle right quadriceps is already stimulated by channel 'right_quadriceps'"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kChannel) + "[[channel]]\nname = 'rq'\nmuscle = 'quadriceps'\nside = 'right'\n"
                                             "start_deg = 1\nstop_deg = 2\ncurrent_mA = 9\n")
                .find("'rq' muscle right quadriceps is already stimulated by channel 'right_quadriceps'"),
            std::string::npos);
}

TEST(PatternFile, DocsTableIsGeneratedFromTheDeclarations) {
  EXPECT_EQ(config::check_generated_docs("docs/cycling-model.md", "pattern-file-keys", pattern_file_keys_markdown()), "");
}

}  // namespace
}  // namespace fesctl::stim
