// The pattern-finding session on the virtual subject S1 with a 20-degree grid (~1 s): the
// kept intervals lie inside the geometric ones, the pattern file loads, and the evened-out
// currents give both sides of a muscle group the same isometric force.
#include "fesctl/sessions/pattern_finding/pattern_finding_session.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "fesctl/config/docs_archive.hpp"

#include "fesctl/plants/cyclist_parameters.hpp"
#include "fesctl/sessions/common/csv_journal.hpp"
#include "fesctl/sessions/common/session_devices.hpp"
#include "fesctl/sessions/common/session_log.hpp"
#include "fesctl/simulation/simulated_devices.hpp"
#include "fesctl/simulation/virtual_dynamometer.hpp"
#include "fesctl/stim/crank_angle.hpp"
#include "fesctl/stim/pattern_file.hpp"

namespace fesctl::sessions {
namespace {

std::string test_dir() {
  return (std::filesystem::temp_directory_path() /
          ("fesctl_pattern_finding_test_" + std::to_string(::getpid())))
      .string();
}

const SessionDefinition& definition() {
  for (const SessionDefinition& d : session_registry())
    if (d.name == "pattern-finding") return d;
  throw std::runtime_error("pattern-finding is not registered");
}

constexpr const char* kShort =
    "subject = \"S1\"\nangle_step_deg = 20.0\nrest_s = 0.3\nstimulation_s = 0.6\naverage_s = 0.3\nrelax_s = "
    "0.6\n";

const SessionOutcome& outcome() {
  static const SessionOutcome o = [] {
    const std::string dir = test_dir();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::ofstream(dir + "/short.toml") << kShort;
    SessionRequest r;
    r.config_path = dir + "/short.toml";
    r.out_dir = dir + "/out";
    r.plots = false;
    r.command = "session pattern-finding";
    return definition().run(r);
  }();
  return o;
}

bool inside(double angle_deg, double start_deg, double stop_deg) {
  return wrap_deg(angle_deg - start_deg) <= span_deg(start_deg, stop_deg) + 1e-9;
}

TEST(PatternFindingSession, KeptIntervalsLieInsideTheGeometricOnes) {
  const nlohmann::json& j = outcome().document;
  ASSERT_EQ(outcome().exit, SessionExit::ok) << outcome().message;
  EXPECT_TRUE(j.at("completed"));
  EXPECT_TRUE(j.at("all_muscles_found"));
  ASSERT_EQ(j.at("muscles").size(), 6u);
  for (const auto& m : j.at("muscles")) {
    const double gs = m.at("geometric_interval_deg")[0], ge = m.at("geometric_interval_deg")[1];
    const double ks = m.at("static_interval_deg")[0], ke = m.at("static_interval_deg")[1];
    EXPECT_TRUE(inside(ks, gs, ge) && inside(ke, gs, ge)) << m.at("muscle");
    EXPECT_LT(span_deg(ks, ke), span_deg(gs, ge) + 1e-9) << m.at("muscle");
    EXPECT_GT(m.at("peak_force_N").get<double>(), 0.0);
    EXPECT_EQ(m.at("points").size(), static_cast<std::size_t>(std::floor(span_deg(gs, ge) / 20.0 + 1e-9)));
  }
}

TEST(PatternFindingSession, WritesAPatternFileThatLoads) {
  ASSERT_EQ(outcome().exit, SessionExit::ok);
  const std::string path = outcome().document.at("pattern_path");
  const stim::PatternSettings p = stim::load_pattern_file(path);
  ASSERT_EQ(p.channels.size(), 6u);
  for (const stim::ChannelSettings& c : p.channels) EXPECT_DOUBLE_EQ(c.latency_s, 0.130);
  EXPECT_TRUE(std::filesystem::exists(test_dir() + "/out/logs/right_quadriceps.csv"));
}

/// find_pattern on S1 without torque noise (the property below is exact only without it).
PatternFindingResult quiet_pattern(const PatternFindingConfig& config, const std::string& dir) {
  plants::CyclistParameters p = plants::cyclist_preset("S1");
  p.torque_noise_Nm = 0.0;
  simulation::SimulatedWorld world(plants::VirtualCyclist(p, 1));
  simulation::SimulatedStimulator stimulator(world);
  simulation::VirtualDynamometer gauge(world);
  std::filesystem::create_directories(dir);
  SessionLog log(dir + "/session.log", nullptr);
  CsvJournal journal(dir + "/logs", "t");
  return find_pattern(config, p.geometry, stimulator, gauge, log, journal);
}

// By hand: the weaker side of a group keeps its test current (its target is its own peak);
// the stronger side gets less. Property: at the stronger side's best angle the proposed
// current gives the weaker side's peak force (linear recruitment of the virtual muscle
// above threshold, plants/virtual_cyclist.hpp), measured again on a fresh, noise-free
// subject (the fatigue of the first sweep, < 1 %, is the difference left).
TEST(PatternFindingSession, EvenedCurrentsGiveBothSidesTheSameForce) {
  PatternFindingConfig config = parse_pattern_finding_config(kShort, "short");
  for (const stim::ChannelSettings& c : plants::subject_preset("S1").pattern.channels)
    config.channels.push_back({c.name, c.channel, c.current_mA});
  const PatternFindingResult first = quiet_pattern(config, test_dir() + "/quiet");
  ASSERT_TRUE(first.completed);
  ASSERT_TRUE(first.all_muscles_found);
  std::map<std::string, const MuscleMeasurement*> by_name;
  for (const MuscleMeasurement& m : first.muscles) by_name[m.muscle] = &m;
  for (const std::string group : {"quadriceps", "hamstrings", "gluteus"}) {
    const MuscleMeasurement& r = *by_name.at("right_" + group);
    const MuscleMeasurement& l = *by_name.at("left_" + group);
    const bool right_weaker = r.kept.peak_force_N <= l.kept.peak_force_N;
    const MuscleMeasurement& weak = right_weaker ? r : l;
    const MuscleMeasurement& strong = right_weaker ? l : r;
    EXPECT_NEAR(*weak.proposed_current_mA, weak.test_current_mA, 1e-9) << group;
    EXPECT_LT(*strong.proposed_current_mA, strong.test_current_mA) << group;

    PatternFindingConfig again_config = config;
    again_config.channels = {{strong.muscle, strong.channel, *strong.proposed_current_mA}};
    const PatternFindingResult again = quiet_pattern(again_config, test_dir() + "/quiet_" + group);
    ASSERT_TRUE(again.completed);
    const IsometricPoint& p = again.muscles.at(0).points.at(strong.kept.peak_index);
    EXPECT_NEAR(p.force_N, weak.kept.peak_force_N, 0.02 * weak.kept.peak_force_N) << group;
  }
}

TEST(PatternFindingSession, RefusesHardwareWithoutADynamometerAndBadKeys) {
  const std::string dir = test_dir() + "/bad";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/hw.toml") << kShort;
  SessionRequest r;
  r.config_path = dir + "/hw.toml";
  r.out_dir = dir + "/out";
  r.devices = "rehastim2:/dev/null";
  EXPECT_THROW(
      {
        try {
          definition().run(r);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("dynamometer"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  EXPECT_THROW(parse_pattern_finding_config("subject = \"S1\"\naverage_s = 2.0\n", "f"),
               std::invalid_argument);
  EXPECT_THROW(parse_pattern_finding_config("subject = \"S1\"\nangle_stepp_deg = 2.0\n", "f"),
               std::invalid_argument);
  EXPECT_THROW(parse_pattern_finding_config(
                   "subject = \"S1\"\n[[channel]]\nmuscle = \"rigth_quadriceps\"\ncurrent_mA = 50\n", "f"),
               std::exception);
  EXPECT_THROW(parse_pattern_finding_config(
                   "subject = \"S1\"\n[[channel]]\nmuscle = \"right_quadriceps\"\ncurrent_mA = 130\n", "f"),
               std::invalid_argument);
}

TEST(PatternFindingSession, TheKeyTableOfTheDocsIsGenerated) {
  EXPECT_EQ(config::check_generated_docs("docs/trike-procedures.md", "pattern-finding-session-keys",
                                         pattern_finding_config_keys_markdown()),
            "");
}

}  // namespace
}  // namespace fesctl::sessions
