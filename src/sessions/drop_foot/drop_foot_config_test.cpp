#include "fesctl/sessions/drop_foot/drop_foot_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/toml_reader.hpp"
#include "fesctl/sessions/common/file_echo_test_support.hpp"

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

// format -> parse -> format is a fixed point, the echo equals the one of the file read, and
// every value written in the file appears unchanged in the echo (walked with toml++).
TEST(DropFootConfig, ExamplesRoundTripThroughTheWriterAndTheEcho) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator("examples")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("drop_foot", 0) == 0 && e.path().extension() == ".toml") files.push_back(e.path().string());
  }
  ASSERT_GE(files.size(), 1u);  // drop_foot.toml
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const DropFootConfig c = load_drop_foot_config(path);
    const std::string text = format_drop_foot_config(c);
    const DropFootConfig back = parse_drop_foot_config(text, "written.toml");
    EXPECT_EQ(format_drop_foot_config(back), text);
    EXPECT_EQ(drop_foot_config_to_json(back), drop_foot_config_to_json(c));
    EXPECT_EQ(back.foot.seed, c.foot.seed);
    testing::expect_file_values_echoed(config::parse_toml_file(path), drop_foot_config_to_json(c), "");
  }
}

// The messages name file, line, full key, value and the violated bound (config/option.hpp).
TEST(DropFootConfig, BoundViolationsNameKeyAndBound) {
  EXPECT_EQ(error_of("strides = 0\n"),
            "test.toml:1: strides = 0: below the smallest allowed value 1 (allowed [1, 10000])");
  EXPECT_EQ(error_of("[swing]\npass_length = 501\n"),
            "test.toml:2: swing.pass_length = 501: above the largest allowed value 500 (allowed [2, 500])");
  EXPECT_EQ(error_of("[learning]\nphase_lead = -2\n"),
            "test.toml:2: learning.phase_lead = -2: below the smallest allowed value -1 (allowed [-1, 40])");
  EXPECT_EQ(error_of("[learning]\nq_cutoff_hz = 0\n"),
            "test.toml:2: learning.q_cutoff_hz = 0: must be greater than 0 (allowed (0, 1000])");
  EXPECT_EQ(error_of("[foot]\nstride_gain_std = 0.5\n"),
            "test.toml:2: foot.stride_gain_std = 0.5: must be less than 0.5 (allowed [0, 0.5))");
  EXPECT_EQ(error_of("[identification]\nexcitation = 0.75\n"),
            "test.toml:2: identification.excitation = 0.75: above the largest allowed value 0.5 (allowed [0, 0.5])");
  // the same declared bounds check a configuration built in code (no file, no line)
  DropFootConfig c;
  c.first_profile.level = 1.5;
  try {
    c.validate();
    ADD_FAILURE() << "level = 1.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "first_profile.level = 1.5: above the largest allowed value 1 (allowed [0, 1])");
  }
}

TEST(DropFootConfig, TheKeyTableOfTheDocsIsGenerated) {
  const std::string table = drop_foot_config_keys_markdown();
  EXPECT_NE(table.find("| `foot.muscle_gain` |"), std::string::npos) << table;
  EXPECT_EQ(config::check_generated_docs("docs/sessions.md", "drop-foot-session-keys", table), "");
}

}  // namespace
}  // namespace fesctl::sessions
