#include "fesctl/plants/subject_file.hpp"

#include <gtest/gtest.h>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::plants {
namespace {

TEST(SubjectFile, ShippedFilesAreThePresets) {
  for (const std::string name : {"S1", "S2"}) {
    const VirtualSubject file = load_subject_file("examples/subjects/" + name + ".toml");
    EXPECT_EQ(format_subject(file), format_subject(subject_preset(name))) << name;
  }
}

TEST(SubjectFile, FormatThenParseIsTheIdentity) {
  for (const std::string name : {"S1", "S2"}) {
    const VirtualSubject s = subject_preset(name);
    const std::string text = format_subject(s);
    const VirtualSubject back = parse_subject(text, name);
    EXPECT_EQ(format_subject(back), text);
    EXPECT_EQ(back.cyclist.muscles.size(), s.cyclist.muscles.size());
    EXPECT_NEAR(back.cyclist.geometry.hip_crank_slope_rad, s.cyclist.geometry.hip_crank_slope_rad, 1e-12);
    ASSERT_EQ(back.pattern.channels.size(), s.pattern.channels.size());
    EXPECT_NEAR(back.pattern.channels[0].start_rad, s.pattern.channels[0].start_rad, 1e-10);
  }
}

TEST(SubjectFile, S1UsesTable6_1AndS2TheTable4_2Geometry) {
  const VirtualSubject s1 = load_subject("S1");
  EXPECT_NEAR(stim::rad_to_deg(s1.pattern.channels[0].start_rad), 55.0, 1e-9);
  EXPECT_EQ(s1.pattern.channels[0].current_mA, 90.0);
  EXPECT_NEAR(s1.pattern.channels[0].latency_s, 0.150, 1e-12);
  const VirtualSubject s2 = load_subject("S2");
  EXPECT_EQ(s2.cyclist.geometry.hip_crank_m, 0.82);
  EXPECT_EQ(s2.cyclist.geometry.thigh_m, 0.44);
  EXPECT_NEAR(s2.pattern.channels[0].latency_s, 0.130, 1e-12);
}

TEST(SubjectFile, ErrorsNameTheKey) {
  auto message = [](const std::string& text) {
    try {
      parse_subject(text, "x.toml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("[trainer]\ncrank_inertia = 2\n").find("x.toml:2: unknown key trainer.crank_inertia (known keys: crank_inertia_kgm2"),
            std::string::npos);
  EXPECT_NE(message("[trainer]\ncrank_inertia_kgm2 = -2\n").find("crank_inertia_kgm2"), std::string::npos);
  EXPECT_NE(message("[[muscle]]\nname = 'q'\nchannel = 9\n").find("channel"), std::string::npos);
  EXPECT_NE(message("[[muscle]]\nname = 'left_gluteus'\ngroup = 'biceps'\n")
                .find("x.toml:3: muscle[0].group = 'biceps': must be one of \"quadriceps\", \"hamstrings\""),
            std::string::npos);
  EXPECT_NE(message("[pattern]\n[[pattern.channel]]\nname = 'x'\nstart_deg = 1\nstop_deg = 2\n")
                .find("x.toml: pattern.channel[0].current_mA is missing"),
            std::string::npos);
  EXPECT_NE(message("[pattern]\ndecision_period_ms = -1\n").find("x.toml [pattern]: pattern decision_period_s must be finite and > 0"), std::string::npos);
  EXPECT_THROW(load_subject("no_such_subject"), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::plants
