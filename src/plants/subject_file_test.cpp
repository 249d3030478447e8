#include "fesctl/plants/subject_file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "fesctl/config/docs_archive.hpp"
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
  EXPECT_NE(message("[[muscle]]\nname = 'right_quadriceps'\nchannel = 9\n").find("x.toml:3: muscle[0].channel = 9"), std::string::npos);
  EXPECT_NE(message("[[muscle]]\nname = 'left_gluteus'\ngroup = 'biceps'\n")
                .find("x.toml:3: muscle[0].group = 'biceps': must be one of \"quadriceps\", \"hamstrings\""),
            std::string::npos);
  EXPECT_NE(message("[pattern]\n[[pattern.channel]]\nname = 'right_quadriceps'\nstart_deg = 1\nstop_deg = 2\n")
                .find("x.toml: pattern.channel[0].current_mA is missing"),
            std::string::npos);
  EXPECT_NE(
      message("[pattern]\ndecision_period_ms = -1\n")
          .find("x.toml:2: pattern.decision_period_ms = -1: must be greater than 0 (allowed (0, 10000])"),
      std::string::npos);
  EXPECT_THROW(load_subject("no_such_subject"), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::plants

namespace fesctl::plants {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_subject(text, "x.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

// Property over the shipped subjects: read -> write -> read gives the same subject (every
// declared key compared through its JSON, doubles exactly) and the same text again.
TEST(SubjectFile, RoundTripOverTheExamples) {
  for (const auto& entry : std::filesystem::directory_iterator("examples/subjects")) {
    if (entry.path().extension() != ".toml") continue;
    const VirtualSubject first = load_subject_file(entry.path().string());
    const std::string text = format_subject(first);
    const VirtualSubject second = parse_subject(text, "written.toml");
    EXPECT_EQ(subject_to_json(second), subject_to_json(first)) << entry.path();
    EXPECT_EQ(second.cyclist.geometry.hip_crank_slope_rad, first.cyclist.geometry.hip_crank_slope_rad);
    EXPECT_EQ(format_subject(second), text) << entry.path();
  }
}

// Issue 21: the pattern of a subject file is checked as strictly as a session file's.
TEST(SubjectFile, PatternAnglesAreCheckedAsInSessionFiles) {
  const std::string channel = "[pattern]\n[[pattern.channel]]\nname = 'right_quadriceps'\ncurrent_mA = 50\n";
  EXPECT_EQ(error_of(channel + "start_deg = 1000\nstop_deg = 10\n"),
            "x.toml:5: pattern.channel[0].start_deg = 1000: above the largest allowed value 360 (allowed [0, 360])");
  EXPECT_NE(error_of(channel + "start_deg = 10\nstop_deg = 10\n").find("x.toml [pattern]: pattern channel "
                                                                      "'right_quadriceps' stop_deg equals start_deg"),
            std::string::npos);
  EXPECT_EQ(error_of("[[muscle]]\nname = 'quadriceps'\n"),
            "x.toml: muscle[0].side: not given, and name = \"quadriceps\": names no side (right, left); give the side");
  EXPECT_EQ(error_of("[sensor]\nencoder_bits = 25\n"),
            "x.toml:2: sensor.encoder_bits = 25: above the largest allowed value 24 (allowed [4, 24])");
  EXPECT_EQ(error_of("[legs]\nthigh_mass_kg = nan\n"), "x.toml:2: legs.thigh_mass_kg = nan: must be finite");
}

TEST(SubjectFile, EachMuscleIsListedOnce) {
  // Expected messages written by hand from the rule: a name, or a side and group, twice.
  const std::string base = "name = 'x'\n";
  const std::string quad = "[[muscle]]\nname = 'right_quadriceps'\nchannel = 0\n";
  EXPECT_EQ(error_of(base + quad + quad),
            "x.toml: cyclist 'x': muscle[1].name = \"right_quadriceps\": muscle[0] has that name already");
  EXPECT_EQ(
      error_of(base + quad +
               "[[muscle]]\nname = 'right_vasti'\ngroup = 'quadriceps'\nside = 'right'\nchannel = 1\n"),
      "x.toml: cyclist 'x': muscle[1] 'right_vasti' is the right quadriceps of muscle[0] 'right_quadriceps' "
      "again");
  EXPECT_EQ(error_of(base + quad + "[[muscle]]\nname = 'left_quadriceps'\nchannel = 1\n"), "no error");
}

TEST(SubjectFile, DirectoriesAndDevicesAreNoSubjects) {
  for (const std::string& path : {std::string("examples"), std::string("/dev/null")}) {
    try {
      load_subject(path);
      FAIL() << path;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "cannot read TOML file '" + path + "': not a regular file");
    }
  }
}

TEST(SubjectFile, CodeBuiltParametersMeetTheSameBounds) {
  CyclistParameters p = cyclist_preset("S1");
  p.crank_inertia_kgm2 = 0.0;
  try {
    p.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "cyclist 'S1': trainer.crank_inertia_kgm2 = 0: must be greater than 0 (allowed (0, 100])");
  }
}

TEST(SubjectFile, DocsTableIsGeneratedFromTheDeclarations) {
  EXPECT_EQ(config::check_generated_docs("docs/cycling-model.md", "subject-file-keys", subject_file_keys_markdown()), "");
}

}  // namespace
}  // namespace fesctl::plants
