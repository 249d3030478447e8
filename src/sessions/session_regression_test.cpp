// The isotonic and drop-foot sessions give the numbers they gave before the sessions were
// restructured into sessions/common + one folder per session. Every expected value below
// was recorded from the pre-refactor implementation at commit 04ed8c0, same seed (the
// examples' seed 1, as README.md and docs/ilc.md run them): `fesctl session
// isotonic-cadence examples/isotonic_cadence.toml --out DIR --no-plots` (and
// isotonic_cadence_s2.toml), `fesctl session drop-foot-ilc examples/drop_foot.toml --out
// DIR`, read from their summary.json. The runs are deterministic (same seed, same
// arithmetic), so the tolerance is 1e-9 relative: only a change of the computation moves
// them. The refactor passed this test against the 04ed8c0 values unchanged.
//
// Then the numerical core changed (roots scaling, spectral-factor root selection and
// refinement, no Diophantine refinement: "poly: roots scale the polynomial ..."). That
// moves the LQG controllers' coefficients by up to 1e-10 relative; the model, the
// margins and every design number below still match 04ed8c0 at 1e-9. The closed-loop
// trials do not: the crank-angle pattern switches channels on and off at angle
// thresholds, so a difference in the 10th digit of a pulse width flips one decision and
// the trial after it differs in the 3rd digit (CT rise time of the first step 2.337 ->
// 1.833 s, the rise time crossing falls a few samples earlier). The trial values (CT, DR,
// ripple, fitness) were therefore re-recorded from this implementation, same seed; they
// guard every later change of the computation the same way.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_config.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_session.hpp"
#include "fesctl/sessions/isotonic/isotonic_config.hpp"
#include "fesctl/sessions/isotonic/isotonic_session.hpp"
#include "fesctl/sessions/motor_assisted_trike/motor_assisted_trike_session.hpp"
#include "test_output_dir.hpp"

namespace fesctl::sessions {
namespace {

void expect_same(double got, double recorded, const char* what) {
  EXPECT_NEAR(got, recorded, 1e-9 * std::max(1.0, std::abs(recorded))) << what;
}

void expect_same(const std::vector<double>& got, const std::vector<double>& recorded, const char* what) {
  ASSERT_EQ(got.size(), recorded.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i], recorded[i], 1e-9 * std::max(1.0, std::abs(recorded[i]))) << what << " [" << i << "]";
  }
}

IsotonicSessionResult run_isotonic(const IsotonicConfig& config, const std::string& name) {
  SessionDevices devices = open_isotonic_devices(config, "sim");
  IsotonicSessionOptions options;
  options.out_dir = fesctl::test::fresh_output_dir("session_regression_" + name).string();
  options.plots = false;
  return run_isotonic_session(config, devices, options);
}

TEST(SessionRegression, IsotonicS1ExampleGivesThePreRefactorNumbers) {
  const IsotonicConfig config = load_isotonic_config("examples/isotonic_cadence.toml");  // seed 1, as the README runs it
  const IsotonicSessionResult r = run_isotonic(config, "isotonics1example");
  const IsotonicSummary& s = r.summary;
  ASSERT_TRUE(s.model && s.with_sd && s.without_sd && s.ct && s.dr && s.ct_without_sd && s.dr_without_sd);
  ASSERT_TRUE(s.ripple_with_sd && s.ripple_without_sd && s.simulation);
  EXPECT_TRUE(s.all_trials_completed);
  EXPECT_EQ(s.model->nk, 4);
  EXPECT_EQ(s.model->nk_method, "correlation");
  expect_same(s.model->dc_gain_rpm_per_us, 0.2530202508080509, "dc_gain");
  expect_same(s.model->time_constant_s, 3.3916003857508197, "time_constant_s");
  expect_same(s.model->rise_time_s, 7.452118049709254, "model rise_time_s");
  expect_same(s.model->plant.B().coefficient_vector(), {0.0037027406390491057}, "B");
  expect_same(s.model->plant.A().coefficient_vector(), {1.0, -0.9853658328642709}, "F");
  std::vector<double> fits;
  for (const CandidateModel& cand : s.model->candidates) fits.push_back(cand.fit_validation_percent);
  expect_same(fits, {68.94873682256079, 69.09502358284205, 69.28232809437318}, "candidate fits");
  expect_same(s.with_sd->margins.gain, 8.2091844395675, "gain margin with S_d");
  expect_same(s.with_sd->margins.phase_deg, 58.439284128559876, "phase margin with S_d");
  expect_same(s.with_sd->margins.max_sensitivity, 1.3258707269028474, "max|S| with S_d");
  expect_same(s.without_sd->margins.gain, 2.7091100544083413, "gain margin without S_d");
  expect_same(s.without_sd->W_at_omega_d, 20.183743945649308, "|W(w_d)| without S_d");
  EXPECT_LT(s.with_sd->W_at_omega_d, 1e-9);  // recorded 1.567926715568979e-13: rounding-level zero
  expect_same(s.ct->rise_times_s, {1.83251222984134, 2.249534087374471, 1.931729937400739, 2.7848443866349584}, "CT rise times");
  expect_same(s.ct->rms_error_rpm, 3.4922338831166964, "CT RMS error");
  expect_same(s.ct->steady_state_error_rpm, 0.6537013384387241, "CT steady-state error");
  expect_same(s.ct_without_sd->rise_time_s, 2.2160324657215695, "CT rise time without S_d");
  expect_same(s.dr->max_deviation_rpm, 6.457010485315813, "DR max deviation");
  expect_same(s.dr->rms_error_rpm, 2.204504916936673, "DR RMS error");
  expect_same(s.dr->last_pulse_width_at_initial_resistance_us - s.dr->first_pulse_width_at_initial_resistance_us, 8.195623843798842, "DR pulse-width rise");
  expect_same(s.dr_without_sd->max_deviation_rpm, 3.502946243101718, "DR max deviation without S_d");
  expect_same(s.ripple_with_sd->cadence_rpm, 0.28845802092347655, "cadence ripple with S_d");
  expect_same(s.ripple_with_sd->pulse_width_us, 0.2991580271303851, "pulse-width ripple with S_d");
  expect_same(s.ripple_without_sd->cadence_rpm, 0.40715391359254555, "cadence ripple without S_d");
  expect_same(s.ripple_without_sd->pulse_width_us, 6.601237845135003, "pulse-width ripple without S_d");
  expect_same(s.simulation->mean_muscle_fitness_at_end, 0.8967430689044652, "muscle fitness");
  // the document: written once, what --json prints, with the header
  std::ifstream file(r.summary_path);
  EXPECT_EQ(nlohmann::json::parse(file).dump(), r.document.dump());
  EXPECT_EQ(r.document["command"], "session isotonic-cadence");
  EXPECT_EQ(r.document["fesctl_version"], fesctl_version());
  EXPECT_EQ(s.prbs.ticks, 4801);
}

TEST(SessionRegression, IsotonicS2ExampleGivesThePreRefactorNumbers) {
  const IsotonicConfig config = load_isotonic_config("examples/isotonic_cadence_s2.toml");  // seed 1, as the README runs it
  const IsotonicSessionResult r = run_isotonic(config, "isotonics2example");
  const IsotonicSummary& s = r.summary;
  ASSERT_TRUE(s.model && s.with_sd && s.without_sd && s.ct && s.dr && s.ct_without_sd && s.dr_without_sd);
  ASSERT_TRUE(s.ripple_with_sd && s.ripple_without_sd && s.simulation);
  EXPECT_TRUE(s.all_trials_completed);
  EXPECT_EQ(s.model->nk, 3);
  EXPECT_EQ(s.model->nk_method, "correlation");
  expect_same(s.model->dc_gain_rpm_per_us, 0.21322221844868014, "dc_gain");
  expect_same(s.model->time_constant_s, 2.129809528013699, "time_constant_s");
  expect_same(s.model->rise_time_s, 4.679567192301564, "model rise_time_s");
  expect_same(s.model->plant.B().coefficient_vector(), {0.004947363953940844}, "B");
  expect_same(s.model->plant.A().coefficient_vector(), {1.0, -0.9767971462358103}, "F");
  std::vector<double> fits;
  for (const CandidateModel& cand : s.model->candidates) fits.push_back(cand.fit_validation_percent);
  expect_same(fits, {69.40743604010888, 69.71007551649619, 69.89952869919043}, "candidate fits");
  expect_same(s.with_sd->margins.gain, 9.913009459927745, "gain margin with S_d");
  expect_same(s.with_sd->margins.phase_deg, 63.6564701353702, "phase margin with S_d");
  expect_same(s.with_sd->margins.max_sensitivity, 1.2889885678895014, "max|S| with S_d");
  expect_same(s.without_sd->margins.gain, 3.103697674551773, "gain margin without S_d");
  expect_same(s.without_sd->W_at_omega_d, 16.831352516139045, "|W(w_d)| without S_d");
  EXPECT_LT(s.with_sd->W_at_omega_d, 1e-9);  // recorded 2.7924421866521336e-12: rounding-level zero
  expect_same(s.ct->rise_times_s, {1.5825430770628124, 1.9760506654520213, 1.531547937062122, 2.787276781808984}, "CT rise times");
  expect_same(s.ct->rms_error_rpm, 3.3633523937232614, "CT RMS error");
  expect_same(s.ct->steady_state_error_rpm, 0.38756684864911706, "CT steady-state error");
  expect_same(s.ct_without_sd->rise_time_s, 1.9785861949166228, "CT rise time without S_d");
  expect_same(s.dr->max_deviation_rpm, 7.09088240061881, "DR max deviation");
  expect_same(s.dr->rms_error_rpm, 2.31685117455292, "DR RMS error");
  expect_same(s.dr->last_pulse_width_at_initial_resistance_us - s.dr->first_pulse_width_at_initial_resistance_us, 9.831308674238073, "DR pulse-width rise");
  expect_same(s.dr_without_sd->max_deviation_rpm, 4.041993671632532, "DR max deviation without S_d");
  expect_same(s.ripple_with_sd->cadence_rpm, 0.16613398675571941, "cadence ripple with S_d");
  expect_same(s.ripple_with_sd->pulse_width_us, 0.29107030912816323, "pulse-width ripple with S_d");
  expect_same(s.ripple_without_sd->cadence_rpm, 0.22608388875312904, "cadence ripple without S_d");
  expect_same(s.ripple_without_sd->pulse_width_us, 2.9032441714649844, "pulse-width ripple without S_d");
  expect_same(s.simulation->mean_muscle_fitness_at_end, 0.8441429321848789, "muscle fitness");
  EXPECT_EQ(s.prbs.ticks, 4801);
}

TEST(SessionRegression, DropFootExampleGivesThePreRefactorNumbers) {
  DropFootConfig config = load_drop_foot_config("examples/drop_foot.toml");  // seed 1, as docs/ilc.md runs it
  const DropFootResult r = run_drop_foot_session(config);
  EXPECT_EQ(r.model.nk, 10);
  expect_same(r.model.num, {1.007142360000927, -0.981073970700271}, "num");
  expect_same(r.model.den, {1.0, -0.9850823480288615}, "den");
  expect_same(r.model.fit_percent, 88.10327778024337, "fit");
  EXPECT_EQ(r.design.phase_lead, 10);
  expect_same(r.design.gamma, 0.592740671487333, "gamma");
  expect_same(r.design.best_lambda, 0.9929082915054472, "best lambda");
  expect_same(r.design.monotone_lambda_max, 1.497544955654889, "monotone lambda max");
  EXPECT_EQ(r.first_full_stride(), 4);
  std::vector<double> pass_lengths, mpl, measured;
  for (const DropFootStride& st : r.strides) {
    pass_lengths.push_back(st.pass_length);
    mpl.push_back(st.error_l1_mpl);
    measured.push_back(st.error_l1_measured);
  }
  expect_same(pass_lengths, {32.0, 36.0, 39.0, 40.0, 40.0, 40.0, 40.0, 40.0, 40.0, 40.0, 40.0, 40.0}, "pass lengths");
  expect_same(mpl, {15.336086892316827, 6.26575434932623, 2.293464532012351, 1.552490080080776, 0.5415822122568893, 1.4552626436566074, 3.4651180994503523, 1.4662289631310053, 0.538800148894175, 1.4821138018605569, 0.7474665110231186, 0.8953270739935415}, "MPL error 1-norms");
  expect_same(measured, {11.815734455248599, 4.814809497924613, 2.018893833748213, 1.552490080080776, 0.5415822122568893, 1.4552626436566074, 3.4651180994503523, 1.4662289631310053, 0.538800148894175, 1.4821138018605569, 0.7474665110231186, 0.8953270739935415}, "measured error 1-norms");
}

// The motor-assisted trike example (seed 1): the numbers recorded from this implementation
// (`fesctl session motor-assisted-trike examples/motor_assisted_trike.toml --out DIR
// --no-plots`, summary.json) when the session was added; they guard every later change of
// the computation (the acceptance criteria are in motor_assisted_trike_session_test.cpp).
TEST(SessionRegression, MotorAssistedTrikeExampleGivesTheRecordedNumbers) {
  const MotorAssistedTrikeConfig config =
      load_motor_assisted_trike_config("examples/motor_assisted_trike.toml");
  const MotorAssistedTrikeResult r =
      run_motor_assisted_trike(config, fesctl::test::fresh_output_dir("session_regression_trike").string());
  ASSERT_TRUE(r.power_run.completed);
  expect_same(r.cadence.mean_rpm, 39.999537368162926, "cadence mean");
  expect_same(r.cadence.rms_error_rpm, 1.3579510537635975, "cadence rms error");
  expect_same(r.motor_power_W, 4.306208771329215, "motor power");
  expect_same(r.rider_power.rms_error_W, 0.30611059053040257, "rider power rms error");
  expect_same(r.threshold_us, 133.42599317499065, "u_thr from the throttle");
  expect_same(r.final_gain_Nm_per_us, 0.01797913795378291, "final b^");
  EXPECT_EQ(r.redesigns, 171u);
  EXPECT_EQ(r.off_revolutions, 32u);
  std::vector<double> rider, motor, throttle;
  for (const TrikePowerPlateau& p : r.rider_power.plateaus) {
    rider.push_back(p.mean_W);
    motor.push_back(p.motor_power_W);
  }
  for (const TrikeThrottleSetting& t : r.throttle) throttle.push_back(t.rider_power_W);
  expect_same(rider, {7.765590104359343, 13.876891840874281, 4.426185143806004, 3.987404938174103, 0.0},
              "plateau rider power");
  expect_same(
      motor,
      {1.6717099126536268, -4.919452614447972, 4.9007015845761694, 8.819530230136904, 12.974828271750177},
      "plateau motor power");
  expect_same(throttle, {5.221767047493331, 13.034378521722275, 9.06627713032182}, "throttle rider power");
}

TEST(SessionRegistry, ListsEachSessionOnceWithADescription) {
  std::vector<std::string> names;
  for (const SessionDefinition& d : session_registry()) {
    names.push_back(d.name);
    EXPECT_FALSE(d.description.empty()) << d.name;
    EXPECT_TRUE(static_cast<bool>(d.run)) << d.name;
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"isotonic-cadence", "drop-foot-ilc", "knee", "ergometer-calibration",
                                      "crank-estimation", "motor-cadence", "ergometer-isokinetic",
                                      "ergometer-isotonic", "pattern-finding", "latency-sweep",
                                      "strength-training", "work-rate", "motor-assisted-trike"}));
}

}  // namespace
}  // namespace fesctl::sessions

