// The latency-sweep session on S1, three values and short trials (~2 s).
#include "fesctl/sessions/latency_sweep/latency_sweep_session.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "fesctl/config/docs_archive.hpp"

namespace fesctl::sessions {
namespace {

const SessionDefinition& definition() {
  for (const SessionDefinition& d : session_registry())
    if (d.name == "latency-sweep") return d;
  throw std::runtime_error("latency-sweep is not registered");
}

SessionOutcome run_file(const std::string& name, const std::string& text,
                        const std::string& devices = "sim") {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("fesctl_latency_sweep_test_" + std::to_string(::getpid())) / name)
                              .string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/c.toml") << text;
  SessionRequest r;
  r.config_path = dir + "/c.toml";
  r.out_dir = dir + "/out";
  r.plots = false;
  r.devices = devices;
  r.command = "session latency-sweep";
  return definition().run(r);
}

TEST(LatencySweepSession, ThreeValuesAndTheChoice) {
  const SessionOutcome o = run_file("three",
                                    "subject = \"S1\"\nlatency_start_ms = 50\nlatency_stop_ms = 250\n"
                                    "latency_step_ms = 100\nsettle_s = 10\nmeasure_s = 10\n");
  ASSERT_EQ(o.exit, SessionExit::ok) << o.message;
  const nlohmann::json& j = o.document;
  ASSERT_EQ(j.at("points").size(), 3u);
  EXPECT_DOUBLE_EQ(j.at("points")[2].at("latency_ms").get<double>(), 250.0);
  EXPECT_TRUE(j.at("completed"));
  ASSERT_FALSE(j.at("chosen_latency_ms").is_null());
  double top = 0.0;
  for (const auto& p : j.at("points")) {
    ASSERT_TRUE(p.at("completed")) << p.at("latency_ms");
    EXPECT_GT(p.at("mean_cadence_rpm").get<double>(), 10.0);
    EXPECT_GT(p.at("ripple_rpm").get<double>(), 0.0);
    top = std::max(top, p.at("mean_cadence_rpm").get<double>());
  }
  // the rule: the chosen one is within 5 % of the top cadence
  EXPECT_GE(j.at("chosen").at("mean_cadence_rpm").get<double>(), 0.95 * top);
  EXPECT_DOUBLE_EQ(j.at("subject_latency_ms").get<double>(), 150.0);  // S1's pattern (Table 6.1)
}

TEST(LatencySweepSession, BadRangeAndLimitsAreRefusedByKey) {
  try {
    run_file("range", "subject = \"S1\"\nlatency_start_ms = 200\nlatency_stop_ms = 100\n");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("latency_stop_ms = 100"), std::string::npos) << e.what();
  }
  EXPECT_THROW(run_file("pw", "subject = \"S1\"\npulse_width_us = 600\n"), std::invalid_argument);
  EXPECT_THROW(run_file("key", "subject = \"S1\"\nlatency_stepp_ms = 10\n"), std::invalid_argument);
}

TEST(LatencySweepSession, TheKeyTableOfTheDocsIsGenerated) {
  EXPECT_EQ(config::check_generated_docs("docs/trike-procedures.md", "latency-sweep-session-keys",
                                         latency_sweep_config_keys_markdown()),
            "");
}

}  // namespace
}  // namespace fesctl::sessions
