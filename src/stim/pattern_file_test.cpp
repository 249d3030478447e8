#include "fesctl/stim/pattern_file.hpp"

#include <gtest/gtest.h>

#include "fesctl/stim/crank_angle.hpp"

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
  EXPECT_NE(message("[[channel]]\nname='x'\nstart_deg=1\ncurrent_mA=3\n").find("t.toml: channel[0].stop_deg is missing"),
            std::string::npos);
  EXPECT_NE(message("decision_period_ms = 50\ndecison = 1\n").find("t.toml:2: unknown key decison"), std::string::npos);
  EXPECT_NE(message("[[channel]]\nname='x'\nstart_deg='a'\nstop_deg=2\ncurrent_mA=3\n")
                .find("t.toml:3: channel[0].start_deg = 'a': must be a number"),
            std::string::npos);
  EXPECT_NE(message("[[channel]]\nname='x'\nstart_deg=1\nstop_deg=2\ncurrent_mA=3\nmode='quad'\n")
                .find("t.toml:6: channel[0].mode = 'quad': must be one of \"single\", \"doublet\", \"triplet\""),
            std::string::npos);
  EXPECT_NE(message("[[channel]]\nname='x'\nstart_deg=1\nstop_deg=2\ncurrent_mA=3\nside='up'\n")
                .find("t.toml:6: channel[0].side = 'up': must be one of \"right\", \"left\""),
            std::string::npos);
  EXPECT_NE(message("[[channel]]\nname='x'\nstart_deg=1\nstop_deg=2\ncurrent_mA=300\n").find("current_mA 300"),
            std::string::npos);
  EXPECT_NE(message("x = [").find("t.toml:1"), std::string::npos);
  EXPECT_THROW(load_pattern_file("no/such/file.toml"), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::stim
