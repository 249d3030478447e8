#include "fesctl/sessions/knee/knee_config.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "fesctl/config/docs_archive.hpp"
#include "fesctl/design/design_spec_toml.hpp"

namespace fesctl::sessions {
namespace {

std::string error_of(const std::string& toml) {
  try {
    parse_knee_config(toml, "t.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(KneeConfig, TheExampleFileHoldsTheDefaults) {
  EXPECT_EQ(format_knee_config(load_knee_config("examples/knee.toml")),
            format_knee_config(KneeSessionConfig{}));
}

TEST(KneeConfig, ControllerDefaultsAreTheDesignFilesOfTable1) {
  const KneeSessionConfig c;
  const KneeControllerSettings* settings[] = {&c.c1, &c.c2, &c.c3};
  for (int i = 0; i < 3; ++i) {
    const design::DesignProblem p =
        design::load_design_problem("examples/design/knee_c" + std::to_string(i + 1) + ".toml");
    EXPECT_EQ(settings[i]->closed_loop_rise_time_s, p.spec.closed_loop_rise_time_s) << i + 1;
    EXPECT_EQ(settings[i]->reference_rise_time_s, p.spec.reference_rise_time_s) << i + 1;
    EXPECT_EQ(settings[i]->gain_scale, p.spec.gain_scale) << i + 1;
  }
  EXPECT_EQ(c.c3.u_max_us, 250.0);  // Fig. 7
}

TEST(KneeConfig, RoundTripsThroughToml) {
  KneeSessionConfig c;
  c.low_extension.angle = 0.3;
  c.prbs.amplitude_us = 20.0;
  EXPECT_EQ(format_knee_config(parse_knee_config(format_knee_config(c), "t.toml")), format_knee_config(c));
}

TEST(KneeConfig, RejectsUnknownKeysAndBadValuesByName) {
  EXPECT_NE(error_of("[ramp]\nduraton_s = 3\n").find("ramp.duraton_s"), std::string::npos);
  EXPECT_NE(error_of("[c3]\nu_max_us = 600\n").find("c3.u_max_us"), std::string::npos);
  EXPECT_NE(error_of("knee = \"X\"\n").find("'X'"), std::string::npos);
  EXPECT_NE(error_of("[tracking]\nduration_s = 10\nsteps = [[12.0, 0.5]]\n").find("tracking.steps[0]"),
            std::string::npos);
  EXPECT_NE(error_of("[low_extension]\nduration_s = 5\n").find("low_extension.duration_s"),
            std::string::npos);
}

TEST(KneeConfig, TheKeyTableOfTheDocsIsGenerated) {
  const std::string table = knee_config_keys_markdown();
  EXPECT_NE(table.find("| `low_extension.angle` |"), std::string::npos) << table;
  EXPECT_EQ(config::check_generated_docs("docs/sessions.md", "knee-session-keys", table), "");
}

}  // namespace
}  // namespace fesctl::sessions
