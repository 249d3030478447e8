// The ergometer-calibration session on the virtual device: summary keys, files, and the
// acceptance criterion (the true constants within 2 sigma of the least-squares estimates).
// Short runs from the session file (8 s per speed) keep the test at about a second.
#include <unistd.h>

#include <string>
#include "fesctl/sessions/ergometer_calibration/ergometer_calibration_session.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "fesctl/config/docs_archive.hpp"

namespace fesctl::sessions {
namespace {

const SessionDefinition& definition() {
  for (const SessionDefinition& d : session_registry())
    if (d.name == "ergometer-calibration") return d;
  throw std::runtime_error("ergometer-calibration is not registered");
}

const SessionOutcome& outcome() {
  static const SessionOutcome o = [] {
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("fesctl_ergometer_calibration_test_" + std::to_string(::getpid())))
                                .string();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::ofstream(dir + "/short.toml")
        << "record_s = 8.0\nsettle_s = 3.0\nstep_hold_s = 3.0\nstep_average_s = 1.5\n";
    SessionRequest r;
    r.config_path = dir + "/short.toml";
    r.out_dir = dir + "/out";
    r.plots = false;
    r.command = "session ergometer-calibration";
    return definition().run(r);
  }();
  return o;
}

TEST(ErgometerCalibrationSession, SummaryCarriesTheDocumentedKeysWithFiniteValues) {
  const nlohmann::json& j = outcome().document;
  EXPECT_EQ(outcome().exit, SessionExit::ok);
  EXPECT_EQ(j.at("session"), "ergometer-calibration");
  for (const char* k :
       {"k_ma", "k_mb", "M_s", "k_f", "residual_std_Nm", "k_ma_std", "k_mb_std", "M_s_std", "k_f_std"})
    EXPECT_TRUE(std::isfinite(j.at("motor_moment").at(k).get<double>())) << k;
  for (const char* k : {"k_lower_a", "k_lower_b", "k_upper_a"})
    EXPECT_TRUE(std::isfinite(j.at("moment_limits").at(k).get<double>())) << k;
  EXPECT_GT(j.at("static_compensation").at("scm").get<int>(), 0);
  for (const char* k : {"k_ma", "k_mb", "M_s", "k_f", "k_lower_a", "k_lower_b", "k_upper_a"})
    EXPECT_TRUE(j.at("truth").contains(k)) << k;
  // summary.json is the document (what --json prints).
  std::ifstream f(outcome().summary_path);
  EXPECT_EQ(nlohmann::json::parse(f), j);
  EXPECT_TRUE(std::filesystem::exists(outcome().report_path));
  const std::string logs = std::filesystem::path(outcome().summary_path).parent_path().string() + "/logs/";
  for (const char* stage :
       {"moment_minus50rpm", "moment_plus30rpm", "lower_limit", "upper_limit", "cadence_reference"})
    EXPECT_GT(std::filesystem::file_size(logs + stage + ".csv"), 1000u) << stage;
}

TEST(ErgometerCalibrationSession, RecoversTheVirtualDevicesConstantsWithinTwoSigma) {
  // The truth is the virtual device's constants (the file's [truth], defaults Table 5.4).
  // Every constant within 2 sigma (simulation's
  // MotorMomentFitWithTheCrankAccelerationRecoversTheTrueConstants says why not 1).
  const nlohmann::json& m = outcome().document.at("motor_moment");
  const nlohmann::json& l = outcome().document.at("moment_limits");
  const nlohmann::json& t = outcome().document.at("truth");
  auto within = [](const nlohmann::json& e, const char* key, double truth, const char* std_key) {
    EXPECT_LE(std::abs(e.at(key).get<double>() - truth), 2.0 * e.at(std_key).get<double>()) << key;
  };
  within(m, "k_ma", t.at("k_ma"), "k_ma_std");
  within(m, "k_mb", t.at("k_mb"), "k_mb_std");
  within(l, "k_lower_a", t.at("k_lower_a"), "k_lower_a_std");
  within(l, "k_lower_b", t.at("k_lower_b"), "k_lower_b_std");
  within(l, "k_upper_a", t.at("k_upper_a"), "k_upper_a_std");
  within(m, "M_s", t.at("M_s"), "M_s_std");
  within(m, "k_f", t.at("k_f"), "k_f_std");
}

TEST(ErgometerCalibrationSession, RejectsUnknownKeysAndBadValuesByName) {
  EXPECT_THROW(parse_ergometer_calibration_config("weight_kgs = 4\n", "t.toml"), std::invalid_argument);
  try {
    parse_ergometer_calibration_config("lower_steps = [0, 25.5, 50]\n", "t.toml");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lower_steps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_ergometer_calibration_config("cadences_rpm = [30.0, 50.0]\n", "t.toml"),
               std::invalid_argument);
}

TEST(ErgometerCalibrationSession, TheKeyTableOfTheDocsIsGenerated) {
  EXPECT_EQ(config::check_generated_docs("docs/sessions.md", "ergometer-calibration-session-keys",
                                         ergometer_calibration_config_keys_markdown()),
            "");
}

}  // namespace
}  // namespace fesctl::sessions
