// The knee session end to end on the virtual knee, with the experiments shortened in the
// session file (about a second of computation). Golden values and their sources:
//  - model (14) of the paper: 0.0005534 q^-2 / (1 - 1.21 q^-1 + 0.41 q^-2), poles
//    0.605 +- 0.2097j (roots by hand: 1.21/2 and sqrt(0.41 - 0.605^2)), DC gain
//    0.0005534 / 0.2 = 0.002767 per us;
//  - the margins of C1-C3 on model (14): Octave margin() of the same loops
//    (src/design/design_test.cpp, DesignKnee.Ifac2000Table1GainScaling).
// Tolerance of "identified model close to (14)": the ARX 2/0/2 cannot represent the knee's
// contraction delay and activation lag exactly (docs/knee.md); poles within 0.1 of (14)'s,
// DC gain within 20 %.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/knee/knee_config.hpp"
#include "test_output_dir.hpp"

namespace fesctl::sessions {
namespace {

// The default experiments (examples/knee.toml, knee "IFAC2000-steady") with shorter ramp,
// tracking and runs.
constexpr const char* kShortSession = R"(
seed = 3
[ramp]
duration_s = 30.0
[tracking]
duration_s = 35.0
initial_angle = 0.6
steps = [[3.0, 0.7], [9.0, 0.9], [15.0, 0.5], [21.0, 0.3], [30.0, 0.8]]
[disturbance]
duration_s = 14.0
moment_steps = [[2.0, -2.0], [3.5, 0.0], [5.0, 8.0], [6.0, 0.0]]
[low_extension]
duration_s = 22.0
judge_window_s = 8.0
)";

class KneeSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(test::fresh_output_dir("knee_session"));
    const std::string file = (*dir_ / "knee.toml").string();
    std::ofstream(file) << kShortSession;
    const SessionDefinition* knee = nullptr;
    for (const SessionDefinition& d : session_registry())
      if (d.name == "knee") knee = &d;
    ASSERT_NE(knee, nullptr);
    SessionRequest request;
    request.config_path = file;
    request.out_dir = (*dir_ / "out").string();
    request.plots = false;
    request.command = "session knee";
    doc_ = new nlohmann::json(knee->run(request).document);
  }
  static void TearDownTestSuite() {
    delete doc_;
    delete dir_;
  }
  static const nlohmann::json& doc() { return *doc_; }
  static std::filesystem::path out() { return *dir_ / "out"; }

 private:
  static nlohmann::json* doc_;
  static std::filesystem::path* dir_;
};
nlohmann::json* KneeSession::doc_ = nullptr;
std::filesystem::path* KneeSession::dir_ = nullptr;

double number(const nlohmann::json& j) {
  EXPECT_TRUE(j.is_number()) << j.dump();
  const double v = j.is_number() ? j.get<double>() : std::nan("");
  EXPECT_TRUE(std::isfinite(v)) << j.dump();
  return v;
}

std::complex<double> upper_pole(const nlohmann::json& poles) {
  EXPECT_EQ(poles.size(), 2u) << poles.dump();
  for (const auto& p : poles)
    if (number(p[1]) >= 0.0) return {number(p[0]), number(p[1])};
  return {};
}

TEST_F(KneeSession, SummaryHasTheDocumentedKeysWithFiniteValues) {
  const nlohmann::json& j = doc();
  for (const char* key : {"A", "B", "nk", "poles", "dc_gain", "fit_validation_percent"})
    EXPECT_TRUE(j["model"].contains(key)) << key;
  for (double a : j["model"]["A"]) EXPECT_TRUE(std::isfinite(a));
  for (double b : j["model"]["B"]) EXPECT_TRUE(std::isfinite(b));
  number(j["model"]["dc_gain"]);
  number(j["model"]["fit_validation_percent"]);
  EXPECT_EQ(j["model"]["nk"], 2);
  EXPECT_GE(j["model"]["order_comparison"].size(), 12u);
  number(j["linearisation_at_0.7"]["dc_gain"]);
  upper_pole(j["linearisation_at_0.7"]["poles"]);
  for (const char* c : {"C1", "C2", "C3"}) {
    for (const char* m : {"margins", "margins_model14"}) {
      number(j["designs"][c][m]["gain"]);
      number(j["designs"][c][m]["phase_deg"]);
    }
  }
  number(j["tracking"]["rms_error"]);
  EXPECT_TRUE(j["low_extension"]["C2"]["stable"].is_boolean());
  number(j["low_extension"]["C2"]["oscillation_amplitude"]);
  EXPECT_TRUE(j["low_extension"]["C3"]["stable"].is_boolean());
  number(j["low_extension"]["C3"]["rms_error"]);
  // summary.json is the document the session returns (and --json prints)
  std::ifstream in(out() / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(in), j);
  EXPECT_TRUE(std::filesystem::exists(out() / "report.html"));
  for (const char* run :
       {"ramp", "prbs", "tracking_c1", "disturbance_c1", "low_extension_c2", "low_extension_c3"})
    EXPECT_TRUE(std::filesystem::exists(out() / "logs" / (std::string(run) + ".csv"))) << run;
}

TEST_F(KneeSession, IdentifiedModelIsCloseToModel14AndThePlantLinearisesToIt) {
  const std::complex<double> p14(0.605, 0.2097), gain14 = 0.0005534 / (1.0 - 1.21 + 0.41);
  const nlohmann::json& j = doc();
  EXPECT_LT(std::abs(upper_pole(j["model"]["poles"]) - p14), 0.1);
  EXPECT_NEAR(number(j["model"]["dc_gain"]), gain14.real(), 0.2 * gain14.real());
  EXPECT_GT(number(j["model"]["fit_validation_percent"]), 70.0);
  // the virtual knee is built to linearise to (14) at 0.7 (plants/knee_model_test.cpp)
  EXPECT_LT(std::abs(upper_pole(j["linearisation_at_0.7"]["poles"]) - p14), 0.002);
  EXPECT_NEAR(number(j["linearisation_at_0.7"]["dc_gain"]), gain14.real(), 0.005 * gain14.real());
}

TEST_F(KneeSession, MarginsOnModel14AreOctavesAndEqualOnTheIdentifiedModel) {
  const nlohmann::json& d = doc()["designs"];
  const double gm[] = {6.684134775, 3.631932442, 7.263864884};
  const double pm[] = {71.67711478, 67.63183459, 78.87480289};
  const char* names[] = {"C1", "C2", "C3"};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(number(d[names[c]]["margins_model14"]["gain"]), gm[c], 1e-3) << names[c];
    EXPECT_NEAR(number(d[names[c]]["margins_model14"]["phase_deg"]), pm[c], 1e-2) << names[c];
    // With A+ = A and B = b_0 the loop is L = q^-nk (b_0 S̄)/(R̄ R_d), and R̄, b_0 S̄ solve
    // R̄ R_d + q^-nk b_0 S̄ = Ā_cl: L depends on Ā_cl and nk only, not on the model.
    EXPECT_NEAR(number(d[names[c]]["margins"]["gain"]), gm[c], 1e-3) << names[c];
  }
}

TEST_F(KneeSession, C1TracksOver03To09AndRejectsPushesLiftsAndSaturation) {
  const nlohmann::json& j = doc();
  EXPECT_LT(number(j["tracking"]["rms_error"]), 0.05);
  // every hold, 0.3 included (§4: "works very well in the range 0.3 ... 0.9"), is held over
  // its last 3 s; at 0.3, the edge of C1's range (unstable below, §4), a decaying ringing is
  // left (peak-to-peak about 0.05 here, C2 at 0.3: about 0.15 and sustained)
  ASSERT_EQ(j["tracking"]["holds"].size(), 6u);
  for (const auto& h : j["tracking"]["holds"]) {
    EXPECT_LT(number(h["rms_error"]), 0.02) << h.dump();
    EXPECT_LT(number(h["peak_to_peak"]), number(h["angle"]) < 0.35 ? 0.08 : 0.03) << h.dump();
  }
  EXPECT_GT(number(j["disturbance"]["saturated_samples"]), 0.0);  // the lift's fall saturates u
  EXPECT_LT(number(j["disturbance"]["final_error"]), 0.02);       // ... and the loop comes back
}

TEST_F(KneeSession, C2IsUnstableAtLowExtensionAndC3IsNot) {
  const nlohmann::json& low = doc()["low_extension"];
  EXPECT_FALSE(low["C2"]["stable"].get<bool>());
  EXPECT_GT(number(low["C2"]["oscillation_amplitude"]), 0.05);
  EXPECT_TRUE(low["C3"]["stable"].get<bool>());
  EXPECT_LT(number(low["C3"]["rms_error"]), 0.03);
}

}  // namespace
}  // namespace fesctl::sessions
