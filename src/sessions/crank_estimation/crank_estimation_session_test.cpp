// The crank-estimation session on the virtual ergometer and rider S1: summary keys, files
// and the acceptance criteria (angle error < 5 deg after convergence in both tests and
// both sensor configurations, k^_omega near the true omega / omega_T, the active torque's
// error bound). Shortest runs the file allows (Tests 35 s, Test P 15 s + 15 s): ~1 s.
#include <unistd.h>

#include <string>
#include "fesctl/sessions/crank_estimation/crank_estimation_session.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "fesctl/config/docs_archive.hpp"

namespace fesctl::sessions {
namespace {

const SessionDefinition& definition() {
  for (const SessionDefinition& d : session_registry())
    if (d.name == "crank-estimation") return d;
  throw std::runtime_error("crank-estimation is not registered");
}

const SessionOutcome& outcome() {
  static const SessionOutcome o = [] {
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("fesctl_crank_estimation_test_" + std::to_string(::getpid())))
                                .string();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::ofstream(dir + "/short.toml")
        << "test_duration_s = 35.0\npassive_duration_s = 15.0\nactive_duration_s = 15.0\n";
    SessionRequest r;
    r.config_path = dir + "/short.toml";
    r.out_dir = dir + "/out";
    r.plots = false;
    r.command = "session crank-estimation";
    return definition().run(r);
  }();
  return o;
}

TEST(CrankEstimationSession, SummaryCarriesTheDocumentedKeysWithFiniteValues) {
  const nlohmann::json& j = outcome().document;
  EXPECT_EQ(outcome().exit, SessionExit::ok);
  EXPECT_TRUE(j.at("all_tests_completed").get<bool>());
  EXPECT_EQ(j.at("session"), "crank-estimation");
  ASSERT_EQ(j.at("tests").size(), 4u);
  for (const nlohmann::json& t : j.at("tests")) {
    EXPECT_TRUE(t.at("name") == "A" || t.at("name") == "B");
    EXPECT_TRUE(t.at("sensors") == "sector_disk" || t.at("sensors") == "absolute");
    for (const char* k :
         {"convergence_time_s", "angle_error_deg_max_after_convergence",
          "angle_error_deg_rms_after_convergence", "cadence_error_rpm_rms", "k_omega_final", "k_omega_true"})
      EXPECT_TRUE(std::isfinite(t.at(k).get<double>())) << k;
  }
  EXPECT_TRUE(std::isfinite(j.at("active_torque").at("rms_error_Nm").get<double>()));
  EXPECT_EQ(j.at("active_torque").at("lut_bins"), 36);
  std::ifstream f(outcome().summary_path);
  EXPECT_EQ(nlohmann::json::parse(f), j);
  EXPECT_TRUE(std::filesystem::exists(outcome().report_path));
  const std::string logs = std::filesystem::path(outcome().summary_path).parent_path().string() + "/logs/";
  for (const char* name : {"A_sector_disk", "A_absolute", "B_sector_disk", "B_absolute", "P"})
    EXPECT_GT(std::filesystem::file_size(logs + name + ".csv"), 10000u) << name;
}

TEST(CrankEstimationSession, AnEkfThatDoesNotConvergeIsRefusedNotReportedAsSuccess) {
  // A threshold of 0.01 deg is below the 8-bit sensor's 1.4 deg quantum: no test can
  // converge, so every test stage is refused and the run exits 2.
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("fesctl_crank_estimation_refused_" + std::to_string(::getpid())))
                              .string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/strict.toml")
      << "test_duration_s = 35.0\npassive_duration_s = 15.0\nactive_duration_s = "
         "15.0\nangle_threshold_deg = 0.01\n";
  SessionRequest r;
  r.config_path = dir + "/strict.toml";
  r.out_dir = dir + "/out";
  r.plots = false;
  r.command = "session crank-estimation";
  const SessionOutcome o = definition().run(r);
  EXPECT_EQ(o.exit, SessionExit::model_refused);
  EXPECT_NE(o.message.find("did not converge"), std::string::npos) << o.message;
  EXPECT_FALSE(o.document.at("all_tests_completed").get<bool>());
  int refused = 0;
  for (const nlohmann::json& s : o.document.at("stages")) refused += s.at("status") == "refused" ? 1 : 0;
  EXPECT_EQ(refused, 4);
  std::filesystem::remove_all(dir);
}

TEST(CrankEstimationSession, MeetsTheDoneWhenCriteria) {
  for (const nlohmann::json& t : outcome().document.at("tests")) {
    SCOPED_TRACE(t.at("name").get<std::string>() + "/" + t.at("sensors").get<std::string>());
    EXPECT_TRUE(t.at("converged").get<bool>());
    EXPECT_LT(t.at("convergence_time_s").get<double>(), 15.0);  // thesis: about 8 s
    EXPECT_LT(t.at("angle_error_deg_max_after_convergence").get<double>(), 5.0);
    // k^_omega follows the load-dependent bias: within 0.5 % of omega / omega_T, which is
    // itself 3-5 % above 1 here (R^ < R).
    EXPECT_NEAR(t.at("k_omega_final").get<double>(), t.at("k_omega_true").get<double>(), 0.005);
    EXPECT_GT(t.at("k_omega_true").get<double>(), 1.02);
  }
  // Active torque: instantaneous error below half the true torque's rms (the crank's
  // inertia torque under the built-in speed ripple is not in (5.27)), per-revolution means
  // within 0.5 N m. The correlation of the instantaneous estimate is 0.5 since the crank
  // carries 0.95 kg m^2 (0.74 with 0.3): the J dw/dt that (5.27)-(5.29) leave out grows with
  // J; the per-revolution means, which the work-rate controller uses, are unaffected
  // (0.14 N m rms either way).
  const nlohmann::json& a = outcome().document.at("active_torque");
  EXPECT_LT(a.at("rms_error_Nm").get<double>(), 0.5 * a.at("rms_true_Nm").get<double>());
  EXPECT_LT(a.at("cycle_mean_error_Nm_rms").get<double>(), 0.5);
  EXPECT_GT(a.at("correlation").get<double>(), 0.45);
}

TEST(CrankEstimationSession, RejectsBadFilesByName) {
  EXPECT_THROW(parse_crank_estimation_config("lut_bin = 36\n", "t.toml"), std::invalid_argument);
  try {
    parse_crank_estimation_config("test_b_pulse_widths_us = [280.0, 270.0]\n", "t.toml");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test_b_pulse_widths_us"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_crank_estimation_config("subject = \"S9\"\n", "t.toml"), std::exception);
}

TEST(CrankEstimationSession, TheKeyTableOfTheDocsIsGenerated) {
  EXPECT_EQ(config::check_generated_docs("docs/sessions.md", "crank-estimation-session-keys",
                                         crank_estimation_config_keys_markdown()),
            "");
}

}  // namespace
}  // namespace fesctl::sessions
