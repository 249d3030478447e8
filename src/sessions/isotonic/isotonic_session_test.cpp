// The isotonic session end to end on the virtual subjects, with short tests (ctest runs it).
#include "fesctl/sessions/isotonic/isotonic_session.hpp"


#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "test_output_dir.hpp"

namespace fesctl::sessions {
namespace {

namespace fs = std::filesystem;

std::string out_dir(const std::string& name) {
  return fesctl::test::fresh_output_dir("isotonic_session_" + name).string();
}

/// An example session, shortened: PRBS 80 s, CT 40 s (50 -> 60 -> 40 rpm), DR 40 s.
IsotonicConfig short_config(const std::string& subject,
                            const std::string& file = "examples/isotonic_cadence.toml") {
  IsotonicConfig c = load_isotonic_config(file);
  c.subject = subject;
  c.prbs.duration_s = 80.0;
  c.prbs.trim_start_s = 10.0;
  c.ct.duration_s = 40.0;
  c.ct.reference_rpm = runtime::StepSchedule(50.0, {{10.0, 60.0}, {25.0, 40.0}});
  c.dr.duration_s = 40.0;
  const double r0 = c.dr.resistance.initial();  // S2 rides at a lighter load
  c.dr.resistance = runtime::StepSchedule(r0, {{18.0, 0.6 * r0}, {29.0, 1.3 * r0}});
  return c;
}

IsotonicSessionResult run(const IsotonicConfig& c, const std::string& name) {
  IsotonicSessionOptions o;
  o.out_dir = out_dir(name);
  o.plots = false;
  SessionDevices devices = open_isotonic_devices(c, "sim");
  return run_isotonic_session(c, devices, o);
}

TEST(IsotonicSession, S1EndToEnd) {
  const IsotonicSessionResult r = run(short_config("S1"), "s1");
  const nlohmann::json& s = r.document;
  ASSERT_TRUE(r.design_accepted);
  EXPECT_TRUE(r.all_trials_completed) << s["stop_reasons"].dump();
  // the virtual S1 is built to identify as seed 000 model M1 (0.233 rpm/us, tau 3.3 s)
  EXPECT_NEAR(s["model"]["dc_gain"].get<double>(), 0.233, 0.233 * 0.3);
  EXPECT_NEAR(s["model"]["time_constant_s"].get<double>(), 3.3, 3.3 * 0.4);
  EXPECT_GE(s["model"]["nk"].get<int>(), 2);
  EXPECT_LE(s["model"]["nk"].get<int>(), 7);
  // tracking with about the specified rise time t_rF = 2 s (10-90 %; designed 2.1 s)
  EXPECT_GT(s["ct"]["rise_time_s"].get<double>(), 1.5);
  EXPECT_LT(s["ct"]["rise_time_s"].get<double>(), 3.5);
  EXPECT_LT(s["ct"]["steady_state_error_rpm"].get<double>(), 1.5);
  EXPECT_LT(s["dr"]["steady_state_error_rpm"].get<double>(), 1.5);
  EXPECT_LT(s["dr"]["max_deviation_rpm"].get<double>(), 12.0);
  // the point of S_d: the pulse width carries almost none of the cadence-frequency
  // ripple, the cadence still does
  const nlohmann::json& with = s["ripple"]["with_sd"];
  const nlohmann::json& without = s["ripple"]["without_sd"];
  EXPECT_LT(with["pulse_width_us"].get<double>(), 0.2 * without["pulse_width_us"].get<double>());
  EXPECT_GT(with["cadence_rpm"].get<double>(), 0.5 * without["cadence_rpm"].get<double>());
  EXPECT_LT(s["controller"]["with_sd"]["W_at_cadence_us_per_rpm"].get<double>(), 1e-6);
  // every file of the session
  const fs::path d = fs::path(r.summary_path).parent_path();
  for (const char* f : {"summary.json", "report.html", "session.log", "logs/prbs.csv", "logs/prbs.mat", "logs/ct.csv",
                        "logs/dr.mat", "logs/ct_without_sd.csv", "logs/dr_without_sd.mat"}) {
    EXPECT_TRUE(fs::exists(d / f)) << f;
  }
  for (const char* k : {"prbs", "ct", "dr", "ct_without_sd", "dr_without_sd"}) EXPECT_EQ(s["stop_reasons"][k], "end_of_test") << k;
}

TEST(IsotonicSession, RefusesAModelBelowTheFitThresholdBeforeDesign) {
  // The same short S1 session once accepted and once with a threshold just above the fit
  // it reaches: the second stops after identification and records why (docs/sessions.md).
  IsotonicConfig c = short_config("S1");
  c.compare_without_sd = false;
  c.ct.duration_s = 12.0;
  c.dr.duration_s = 8.0;
  c.ct.reference_rpm = runtime::StepSchedule(50.0, {{5.0, 55.0}});
  c.dr.resistance = runtime::StepSchedule(c.dr.resistance.initial(), {});
  const IsotonicSessionResult accepted = run(c, "fit_accepted");
  ASSERT_TRUE(accepted.model_accepted);
  const double fit = accepted.document["model"]["acceptance"]["fit_percent"].get<double>();
  EXPECT_TRUE(accepted.document["all_tests_completed"].get<bool>());

  c.identification.min_fit_percent = fit + 0.01;
  const IsotonicSessionResult r = run(c, "fit_refused");
  const nlohmann::json& s = r.document;
  EXPECT_FALSE(r.model_accepted);
  EXPECT_FALSE(r.design_accepted);
  EXPECT_NE(r.model_refusal.find("below identification.min_fit_percent"), std::string::npos)
      << r.model_refusal;
  EXPECT_FALSE(s["model_accepted"].get<bool>());
  EXPECT_FALSE(s["all_tests_completed"].get<bool>());
  EXPECT_FALSE(s.contains("controller"));
  EXPECT_FALSE(s.contains("ct"));
  EXPECT_NEAR(s["model"]["acceptance"]["fit_percent"].get<double>(), fit, 1e-12);  // same seed, same model
  std::map<std::string, std::string> status;
  for (const nlohmann::json& st : s["stages"])
    status[st["stage"].get<std::string>()] = st["status"].get<std::string>();
  EXPECT_EQ(status["prbs"], "completed");
  EXPECT_EQ(status["identification"], "refused");
  EXPECT_EQ(status["design"], "not_run");
  EXPECT_EQ(status["ct"], "not_run");
  EXPECT_EQ(status["dr"], "not_run");
  EXPECT_EQ(status.count("ct_without_sd"), 0u);  // not planned: compare_without_sd = false
  EXPECT_FALSE(fs::exists(fs::path(r.summary_path).parent_path() / "logs/ct.csv"));
}

TEST(IsotonicSession, S2EndToEnd) {
  // S2 rides at 0.6 of the nominal load (it cannot reach 60 rpm at the nominal one)
  const IsotonicSessionResult r = run(short_config("S2", "examples/isotonic_cadence_s2.toml"), "s2");
  const nlohmann::json& s = r.document;
  ASSERT_TRUE(r.design_accepted);
  EXPECT_TRUE(r.all_trials_completed) << s["stop_reasons"].dump();
  // faster and weaker than S1 (seed 000 M2: 0.12 rpm/us, tau 1.5 s at the nominal load;
  // at the lighter load the gain is higher)
  EXPECT_LT(s["model"]["time_constant_s"].get<double>(), 2.5);
  EXPECT_LT(s["model"]["dc_gain"].get<double>(), 0.233);
  EXPECT_GT(s["ct"]["rise_time_s"].get<double>(), 1.5);
  EXPECT_LT(s["ct"]["rise_time_s"].get<double>(), 3.5);
  EXPECT_LT(s["ct"]["steady_state_error_rpm"].get<double>(), 2.0);
  EXPECT_LT(s["ripple"]["with_sd"]["pulse_width_us"].get<double>(),
            0.3 * s["ripple"]["without_sd"]["pulse_width_us"].get<double>());
  EXPECT_LT(s["dr"]["steady_state_error_rpm"].get<double>(), 2.0);
}

TEST(IsotonicSession, SameSeedSameNumbersOtherSeedOtherNumbers) {
  IsotonicConfig c = short_config("S1");
  c.compare_without_sd = false;
  c.ct.duration_s = 20.0;
  c.ct.reference_rpm = runtime::StepSchedule(50.0, {{10.0, 60.0}});
  c.dr.duration_s = 25.0;
  c.dr.resistance = runtime::StepSchedule(1.0, {{18.0, 0.6}});
  nlohmann::json a = run(c, "seed_a").document, b = run(c, "seed_b").document;
  a.erase("timing");  // wall-clock measurements, the only thing allowed to differ
  b.erase("timing");
  EXPECT_EQ(a.dump(), b.dump());
  c.seed = 2;
  nlohmann::json other = run(c, "seed_c").document;
  EXPECT_NE(other["model"]["B"], a["model"]["B"]);
}

TEST(IsotonicSession, BadSubjectIsRejectedBeforeAnyStimulation) {
  IsotonicConfig c = short_config("S9");
  IsotonicSessionOptions o;
  o.out_dir = out_dir("bad_subject");
  o.plots = false;
  try {
    SessionDevices devices = open_isotonic_devices(c, "sim");
    run_isotonic_session(c, devices, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("subject = 'S9'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::path(o.out_dir) / "logs/prbs.csv"));  // nothing ran
  c.subject = "S1";
  EXPECT_THROW(open_isotonic_devices(c, "rehastim3:/dev/null"), std::invalid_argument);
  // hardware needs the channels in the file
  EXPECT_THROW(open_isotonic_devices(c, "rehastim2:/dev/ttyUSB7"), std::invalid_argument);
}

TEST(IsotonicSession, OperatorStopEndsTheSessionAndKeepsTheRecord) {
  const std::atomic<bool> stop{true};  // as if Ctrl-C came right at the start
  IsotonicSessionOptions o;
  o.out_dir = out_dir("operator_stop");
  o.plots = false;
  o.stop_flag = &stop;
  SessionDevices devices = open_isotonic_devices(short_config("S1"), "sim");
  const IsotonicSessionResult r = run_isotonic_session(short_config("S1"), devices, o);
  EXPECT_EQ(r.document["stop_reasons"]["prbs"], "operator_stop");
  EXPECT_FALSE(r.all_trials_completed);
  EXPECT_FALSE(r.document.contains("ct"));
  EXPECT_TRUE(fs::exists(r.summary_path));
  EXPECT_TRUE(fs::exists(r.report_path));
  EXPECT_TRUE(fs::exists(fs::path(o.out_dir) / "logs/prbs.csv"));
}

TEST(IsotonicSession, RefusedDesignRunsNoClosedLoopTest) {
  IsotonicConfig c = short_config("S1");
  c.design.min_phase_margin_deg = 89.0;
  const IsotonicSessionResult r = run(c, "refused");
  EXPECT_FALSE(r.design_accepted);
  EXPECT_FALSE(r.document.contains("ct"));
  EXPECT_NE(r.document["controller"]["with_sd"]["refusal"].get<std::string>().find("phase margin"), std::string::npos);
  EXPECT_TRUE(fs::exists(r.report_path));
  // the configuration in effect is echoed, with the keys of the session file
  EXPECT_EQ(r.document["config"], isotonic_config_to_json(c));
  EXPECT_EQ(r.document["config"]["design"]["min_phase_margin_deg"], 89.0);
  EXPECT_EQ(r.document["config"]["subject"], "S1");
}

}  // namespace
}  // namespace fesctl::sessions
