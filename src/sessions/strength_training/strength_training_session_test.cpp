// The strength-training session on the simulated stimulator and S1: two cycles (48 s).
#include "fesctl/sessions/strength_training/strength_training_session.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "fesctl/config/docs_archive.hpp"

namespace fesctl::sessions {
namespace {

const SessionDefinition& definition() {
  for (const SessionDefinition& d : session_registry())
    if (d.name == "strength-training") return d;
  throw std::runtime_error("strength-training is not registered");
}

std::string test_dir() {
  return (std::filesystem::temp_directory_path() /
          ("fesctl_strength_training_test_" + std::to_string(::getpid())))
      .string();
}

SessionOutcome run_file(const std::string& name, const std::string& text,
                        const std::string& devices = "sim") {
  const std::string dir = test_dir() + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/c.toml") << text;
  SessionRequest r;
  r.config_path = dir + "/c.toml";
  r.out_dir = dir + "/out";
  r.plots = false;
  r.devices = devices;
  r.command = "session strength-training";
  return definition().run(r);
}

// By hand: at 20 Hz the ticks of one 12-s phase are t = k / 20, k = 0..239; the envelope
// is above 0 for 0 < t < 10 s, i.e. k = 1..199: 199 pulses per channel and phase, 2 cycles
// -> 398 pulses and 19.9 s of stimulation on every channel.
TEST(StrengthTrainingSession, TwoCyclesOnTheVirtualSubject) {
  const SessionOutcome o = run_file("two", "subject = \"S1\"\nweek = 2\nbout_min = 0.8\n");
  ASSERT_EQ(o.exit, SessionExit::ok) << o.message;
  const nlohmann::json& j = o.document;
  EXPECT_EQ(j.at("session"), "strength-training");
  EXPECT_TRUE(j.at("completed"));
  EXPECT_EQ(j.at("cycles_completed"), 2);
  EXPECT_EQ(j.at("ticks"), 960);
  EXPECT_EQ(j.at("regime").at("daily"), "2x30 min");
  ASSERT_EQ(j.at("muscles").size(), 4u);  // S1's two quadriceps and two hamstrings channels
  for (const auto& m : j.at("muscles")) {
    EXPECT_EQ(m.at("pulses"), 398) << m.at("muscle");
    EXPECT_NEAR(m.at("stimulated_s").get<double>(), 19.9, 1e-9);
    EXPECT_NEAR(m.at("max_pulse_width_us").get<double>(), 250.0, 1e-9);
    const double fitness = m.at("fitness_at_end");
    EXPECT_LT(fitness, 1.0);  // stimulated muscles fatigue (T_fat = 250 s) ...
    EXPECT_GT(fitness, 0.9);  // ... by less than 20 s x 1 / 250 s
  }
  std::ifstream journal(test_dir() + "/two/out/logs/bout.csv");
  std::string header;
  std::getline(journal, header);
  EXPECT_EQ(header.rfind("t_s,group,envelope", 0), 0u);
}

TEST(StrengthTrainingSession, WeekGivesTheBoutAndLimitsAreCheckedBeforeAnyPort) {
  EXPECT_THROW(run_file("week", "subject = \"S1\"\nweek = 60\n"), std::invalid_argument);
  // 150 mA is above the RehaStim2's range: refused naming the key before /dev/null is opened
  try {
    run_file("range",
             "subject = \"S1\"\nmax_current_mA = 150\n[[channel]]\nmuscle = \"right_quadriceps\"\ncurrent_mA "
             "= 60\n",
             "rehastim2:/dev/null");
    ADD_FAILURE() << "accepted 150 mA";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_current_mA = 150"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("RehaStim2's range"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      run_file("glute", "subject = \"S1\"\n[[channel]]\nmuscle = \"right_gluteus\"\ncurrent_mA = 60\n"),
      std::invalid_argument);
}

TEST(StrengthTrainingSession, TheKeyTableOfTheDocsIsGenerated) {
  EXPECT_EQ(config::check_generated_docs("docs/trike-procedures.md", "strength-training-session-keys",
                                         strength_training_config_keys_markdown()),
            "");
}

}  // namespace
}  // namespace fesctl::sessions
