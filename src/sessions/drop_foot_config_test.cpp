#include "fesctl/sessions/drop_foot_config.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace fesctl::sessions {
namespace {

std::string error_of(const std::string& toml) {
  try {
    parse_drop_foot_config(toml, "test.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DropFootConfig, ExampleFileHoldsTheSeedSettings) {
  const DropFootConfig c = load_drop_foot_config("examples/drop_foot.toml");
  EXPECT_EQ(c.swing.pass_length, 40);           // 0.8 s at 50 Hz
  EXPECT_DOUBLE_EQ(c.learning.lambda, 0.6);      // Bild 7
  EXPECT_EQ(c.learning.q_order, 2);              // §4: 2nd order Butterworth ...
  EXPECT_DOUBLE_EQ(c.learning.q_cutoff_hz, 5.0); // ... at 5 Hz
  EXPECT_DOUBLE_EQ(c.foot.Ts_s, 0.02);
}

TEST(DropFootConfig, EmptyFileGivesDefaults) {
  const DropFootConfig c = parse_drop_foot_config("", "empty.toml");
  EXPECT_EQ(c.strides, DropFootConfig{}.strides);
  EXPECT_EQ(c.learning.learning_matrix, "diagonal");
}

TEST(DropFootConfig, UnknownKeysAndBadValuesAreNamed) {
  EXPECT_NE(error_of("[learning]\nlamda = 0.5\n").find("learning.lamda"), std::string::npos);
  EXPECT_NE(error_of("[learning]\nlambda = -1\n").find("learning.lambda"), std::string::npos);
  EXPECT_NE(error_of("[learning]\nlearning_matrix = \"magic\"\n").find("magic"), std::string::npos);
  EXPECT_NE(error_of("[swing]\npass_length = 1\n").find("swing.pass_length"), std::string::npos);
  EXPECT_NE(error_of("[foot]\nmuscle_gain = 0\n").find("muscle_gain"), std::string::npos);
  EXPECT_NE(error_of("[first_profile]\nlevel = 1.5\n").find("first_profile.level"), std::string::npos);
  EXPECT_NE(error_of("strides = 0\n").find("strides"), std::string::npos);
  EXPECT_NE(error_of("seed = [\n").find("TOML syntax error"), std::string::npos);
}

}  // namespace
}  // namespace fesctl::sessions
