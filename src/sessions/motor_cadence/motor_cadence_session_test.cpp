#include "fesctl/sessions/motor_cadence/motor_cadence_session.hpp"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/design/design_spec_toml.hpp"
#include "fesctl/runtime/live_feed.hpp"
#include "fesctl/runtime/operator_stop.hpp"
#include "fesctl/sessions/motor_cadence/motor_commands.hpp"
#include "test_output_dir.hpp"

namespace fesctl::sessions {
namespace {

TEST(MotorCadenceConfig, ReadsTheExampleAndRejectsBadKeysNamingThem) {
  const MotorCadenceConfig c = load_motor_cadence_config("examples/motor_cadence.toml");
  EXPECT_EQ(c.prbs.samples, 2000);
  EXPECT_EQ(c.prbs.hold_samples, 50);
  EXPECT_DOUBLE_EQ(c.controller_Ts_s(), 0.02);  // 4 ticks of 5 ms
  EXPECT_EQ(c.design_path(), "examples/design/motor_cadence_repetitive.toml");
  const auto error_of = [](const std::string& text) {
    try {
      parse_motor_cadence_config(text, "t.toml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error_of("[prbs]\nsampels = 10\n").find("prbs.sampels"), std::string::npos);
  EXPECT_NE(error_of("[test_c]\nrepetitive_on_s = 8\n").find("test_c.repetitive_on_s = 8"),
            std::string::npos);
  EXPECT_NE(error_of("[loop]\ntick_ms = 0\n").find("loop.tick_ms = 0"), std::string::npos);
}

TEST(MotorCadenceConfig, TheKeyTableOfTheDocsIsGenerated) {
  EXPECT_EQ(config::check_generated_docs("docs/sessions.md", "motor-cadence-session-keys",
                                         motor_cadence_config_keys_markdown()),
            "");
}

TEST(MotorCadence, ThesisModelDcGainIsItsFormulaNotThePrintedValue) {
  // by hand: 0.3217 / (1 - 0.4576) = 0.59310; the thesis prints 1.16 rpm/%
  EXPECT_NEAR(ThesisMotorModel::dc_gain_rpm_per_percent(), 0.59310, 5e-5);
}

TEST(MotorCadence, MeasuredPeriodsOnAGeometricDecay) {
  // Synthetic trace: error 2 sin(4 pi k / N) (second harmonic, amplitude 2) before the
  // switch-on, then amplitude 2 * 0.5^p in period p. By hand: per-period amplitudes relative
  // to the baseline 1, .5, .25, .125, .0625, ...; three-period means .583 (p = 2), .292,
  // .146, .0729 (p = 5) <= 0.1 -> the 6th period.
  const int N = 50;
  ErgometerTrace t;
  for (int k = -4 * N; k < 12 * N; ++k) {
    const int p = k < 0 ? -1 : k / N;
    const double amplitude = p < 0 ? 2.0 : 2.0 * std::pow(0.5, p);
    t.t_s.push_back(10.0 + 0.02 * k);
    t.reference_rpm.push_back(40.0);
    t.cadence_rpm.push_back(40.0 + amplitude * std::sin(4.0 * std::numbers::pi * k / N));
  }
  std::vector<double> a;
  const std::optional<int> periods = measured_periods_to_10pct(t, N, 10.0, 4.0, 100.0, a);
  ASSERT_TRUE(periods.has_value());
  EXPECT_EQ(*periods, 6);
  ASSERT_GE(a.size(), 3u);
  EXPECT_NEAR(a[0], 2.0, 1e-9);  // the DFT bin of a whole-period sine is exact
  EXPECT_NEAR(a[2], 0.5, 1e-9);
  // no decay after the switch-on: never absorbed
  for (std::size_t i = 0; i < t.size(); ++i)
    t.cadence_rpm[i] = 40.0 + 2.0 * std::sin(4.0 * std::numbers::pi * (static_cast<double>(i) - 4 * N) / N);
  EXPECT_FALSE(measured_periods_to_10pct(t, N, 10.0, 4.0, 100.0, a).has_value());
}

TEST(MotorCadence, PeriodicPeakToPeakRemovesNonPeriodicNoise) {
  // sine of amplitude 1 (peak to peak 2) plus +-0.5 alternating per period: the period
  // means cancel the alternation over an even number of periods -> 2 (by hand)
  const int N = 40;
  std::vector<double> t, y;
  for (int k = 0; k < 4 * N; ++k) {
    t.push_back(0.02 * k);
    y.push_back(std::sin(2.0 * std::numbers::pi * k / N) + ((k / N) % 2 == 0 ? 0.5 : -0.5));
  }
  EXPECT_NEAR(periodic_peak_to_peak(t, y, N, 0.0, 100.0), 2.0, 1e-3);
  EXPECT_NEAR(peak_to_peak(t, y, 0.0, 100.0), 3.0, 1e-3);
  // about the period mean only the alternation is left: +-0.5 -> standard deviation 0.5
  EXPECT_NEAR(nonperiodic_std(t, y, N, 0.0, 100.0), 0.5, 1e-9);
}

/// The 5 ms loop with EKF, pattern decisions every tick, stimulation and the RST with the
/// plug-in of the thesis model (5.34) every 4th tick; with `live`, installed as the live view.
void check_ticks_allocate_nothing(runtime::LiveFeed* live) {
  const design::DesignProblem problem =
      design::load_design_problem("examples/design/motor_cadence_repetitive.toml");
  const design::Design d = design::design_controller(problem.plant, problem.spec);
  runtime::install_live_feed(live);
  ErgometerRigSettings s;
  ErgometerRig rig(s, ergometer_pattern("S1", {stim::MuscleGroup::quadriceps}));
  rig.start(0.0, 40.0);
  rig.duty_cycle_mode();
  SwitchedRst controller(d.feedback_rst, d.rst, 0.5);
  controller.reset(40.0 / problem.plant.dc_gain(), 40.0, 40.0);
  const runtime::StepSchedule pw(300.0);
  ErgometerPhase phase;
  phase.duration_s = 3.0;
  phase.motor = &controller;
  phase.pulse_width_us = &pw;
  phase.reference_rpm = 40.0;
  ErgometerTrace trace;
  rig.begin(phase, trace);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(rig.tick(trace));
  fesctl::testing::AllocationCounter counter;
  int ticks = 0;
  while (rig.tick(trace)) ++ticks;
  EXPECT_EQ(counter.count(), 0u);
  runtime::install_live_feed(nullptr);
  EXPECT_EQ(ticks, 600 - 20);
  EXPECT_TRUE(controller.switched());
  EXPECT_EQ(trace.size(), 150u);  // one row per controller tick (20 ms)
  EXPECT_EQ(rig.timing().compute_s().count, 600);
  if (live != nullptr) {  // every recorded row went to the view, the newest one last
    EXPECT_EQ(live->published(), trace.size());
    const runtime::LiveSample newest = live->latest();
    EXPECT_EQ(newest.t_s, trace.t_s.back());
    EXPECT_EQ(newest.cadence_rpm, trace.cadence_rpm.back());
    EXPECT_EQ(newest.reference_rpm, 40.0);
    EXPECT_EQ(newest.channel_count, 2u);  // both quadriceps channels of S1's pattern
  }
}

TEST(ErgometerRig, TickAllocatesNothing) { check_ticks_allocate_nothing(nullptr); }

TEST(ErgometerRig, PublishesEachRecordedRowToTheLiveViewAllocatingNothing) {
  runtime::LiveFeed live;
  check_ticks_allocate_nothing(&live);
}

TEST(PeriodTrackingRepetitive, ReferenceChangeRedesignsForTheNewNAllocatingNothing) {
  // The plug-in of the thesis model (5.34) at 40 rpm, delay line sized for 20 rpm: by hand
  // (5.33) N = floor(60 / (r 0.02)): 40 rpm 75, 50 rpm 60, 30 rpm 100, 20 rpm 150, 15 rpm 200.
  const design::DesignProblem problem =
      design::load_design_problem("examples/design/motor_cadence_repetitive.toml");
  const design::Design d = design::design_controller(problem.plant, problem.spec);
  ASSERT_EQ(d.repetitive->spec.period_samples, 75);
  EXPECT_EQ(period_samples_5_33(20.0, 0.02), 150);
  PeriodTrackingRepetitive c(control::prepare_repetitive_rst_law(d.feedback_rst, *d.repetitive),
                             period_samples_5_33(20.0, 0.02), 0.02, 40.0);
  c.reset(40.0 / problem.plant.dc_gain(), 40.0, 40.0);
  static_assert(noexcept(c.duty_percent(0.0, 40.0, 40.0)));
  std::vector<int> periods;
  periods.reserve(8);
  double acc = 0.0;
  {
    fesctl::testing::AllocationCounter counter;
    int k = 0;
    for (const double r : {40.0, 50.0, 30.0, 15.0, 20.0}) {
      for (int i = 0; i < 400; ++i, ++k) acc += c.duty_percent(0.02 * k, r, r + std::sin(0.084 * k));
      periods.push_back(c.period_samples());
    }
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(std::isfinite(acc));
  // 15 rpm asks for N = 200, beyond the delay line: refused, N = 100 kept
  EXPECT_EQ(periods, (std::vector<int>{75, 60, 100, 100, 150}));
  EXPECT_EQ(c.redesigns(), 3);
  EXPECT_EQ(c.refused(), 1);
}

/// A motor command that presses the operator stop at stop_at_s (as Ctrl-C or the live
/// view's button would) and otherwise holds a constant duty cycle.
class StopPressingCommand final : public MotorCommand {
 public:
  StopPressingCommand(std::atomic<bool>& stop, double stop_at_s) : stop_(stop), stop_at_s_(stop_at_s) {}
  double duty_percent(double t_s, double, double) noexcept override {
    if (t_s >= stop_at_s_) stop_.store(true);
    return 40.0;
  }

 private:
  std::atomic<bool>& stop_;
  double stop_at_s_;
};

TEST(ErgometerRig, OperatorStopEndsThePhaseAtTheNextTick) {
  std::atomic<bool> stop{false};
  runtime::install_operator_stop(&stop);
  ErgometerRig rig(ErgometerRigSettings{}, ergometer_pattern("S1", {stim::MuscleGroup::quadriceps}));
  rig.start(0.0, 40.0);
  rig.duty_cycle_mode();
  StopPressingCommand command(stop, 1.0);
  const runtime::StepSchedule pw(300.0);
  ErgometerPhase phase;
  phase.duration_s = 3.0;
  phase.motor = &command;
  phase.pulse_width_us = &pw;
  phase.reference_rpm = 40.0;
  ErgometerTrace trace;
  const ErgometerPhaseResult result = rig.run(phase, trace);
  runtime::install_operator_stop(nullptr);
  EXPECT_FALSE(result.completed);
  EXPECT_EQ(result.stop_reason, "operator_stop");
  // pressed at the first controller tick (every 20 ms) from 1 s on, the last one recorded;
  // seen at the very next 5 ms tick
  EXPECT_GE(trace.t_s.back(), 1.0);
  EXPECT_LT(trace.t_s.back(), 1.02);
  EXPECT_NEAR(result.stop_time_s - trace.t_s.back(), 0.005, 1e-9);
}

TEST(MotorCadenceSession, ExampleSessionMeetsTheThesisClaims) {
  // The whole example session (Test PRBS 40 s, Test C 100 s and its built-in comparison):
  // about 2 s here.
  const std::string out = fesctl::test::fresh_output_dir("motor_cadence_example").string();
  SessionRequest request;
  request.config_path = "examples/motor_cadence.toml";
  request.out_dir = out;
  request.plots = false;
  const SessionOutcome o = motor_cadence_session().run(request);
  ASSERT_EQ(o.exit, SessionExit::ok) << o.message;
  const nlohmann::json& j = o.document;
  for (const char* key : {"A", "B", "C", "nk", "dc_gain"}) EXPECT_TRUE(j["model"].contains(key)) << key;
  // The virtual device's static gain, by hand from its defaults: U / (100 k_v) = 12.42 / 200
  // rad/s = 0.593 rpm per %, (5.34)'s own coefficients (the thesis prints 1.16). Identified
  // from the device's cadence samples.
  const double gain = j["model"]["dc_gain"].get<double>();
  EXPECT_NEAR(gain, ThesisMotorModel::dc_gain_rpm_per_percent(), 0.05 * 0.593);
  // Coefficient by coefficient within 15 % of (5.34) (0.3217 q^-3 / (1 - 0.4576 q^-1)): the
  // crank plus the S1 legs' inertia makes (5.34)'s time constant J R / (k_m k_v)
  // (plants::ErgometerParameters::crank_inertia_kgm2).
  ASSERT_EQ(j["model"]["A"].size(), 2u);
  ASSERT_EQ(j["model"]["B"].size(), 1u);
  EXPECT_NEAR(j["model"]["B"][0].get<double>(), ThesisMotorModel::b0, 0.15 * ThesisMotorModel::b0);
  EXPECT_NEAR(j["model"]["A"][1].get<double>(), ThesisMotorModel::a1, 0.15 * -ThesisMotorModel::a1);
  EXPECT_LE(std::abs(j["model"]["compared_with_5_34"]["b0_relative"].get<double>()), 0.15);
  EXPECT_LE(std::abs(j["model"]["compared_with_5_34"]["a1_relative"].get<double>()), 0.15);
  EXPECT_EQ(j["model"]["cadence_signal"], "device");
  // The EKF's cadence lags (its random walk, R_w = 0.1 rpm^2 per tick): the same fit on it
  // has a slower pole (docs/ergometer-control.md).
  EXPECT_LT(j["model"]["from_ekf_cadence"]["A"][1].get<double>(), j["model"]["A"][1].get<double>());
  EXPECT_EQ(j["model"]["nk"].get<int>(), 3);
  EXPECT_TRUE(j["model"]["converged"].get<bool>());
  // design: N = floor(1 / (40/60 rev/s * 0.02 s)) = 75 (5.33); 13 periods as the design
  // module's own test of the thesis model (docs/design.md)
  EXPECT_EQ(j["design"]["repetitive"]["period_samples"].get<int>(), 75);
  ASSERT_TRUE(j["design"]["repetitive"]["periods_to_10pct"].is_number());
  EXPECT_LT(j["design"]["margins"]["max_sensitivity"].get<double>(), 2.0);
  const nlohmann::json& c = j["test_c"];
  EXPECT_GE(c["disturbance_torque_Nm"].get<double>(), 4.0);
  const nlohmann::json& v = c["cadence_variation_rpm"];
  EXPECT_GT(v["builtin"].get<double>(), 4.0);  // "several rpm" (thesis: about 8)
  EXPECT_LT(v["with_repetitive"].get<double>(), v["feedback_only"].get<double>());
  EXPECT_LT(v["feedback_only"].get<double>(), v["builtin"].get<double>());
  EXPECT_LT(c["periodic_variation_rpm"]["with_repetitive"].get<double>(), 1.0);
  // The thesis' claim (§5.8): the amplitude of the cadence variation below 1 rpm with the
  // plug-in; the amplitude is half the peak to peak (checked against it here).
  const nlohmann::json& amp = c["cadence_amplitude_rpm"];
  EXPECT_LT(amp["with_repetitive"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(amp["builtin"].get<double>(), 0.5 * v["builtin"].get<double>());
  EXPECT_DOUBLE_EQ(amp["with_repetitive"].get<double>(), 0.5 * v["with_repetitive"].get<double>());
  ASSERT_TRUE(c["periods_to_10pct_measured"].is_number());
  // Accepted when the measured periods to absorb the disturbance within two of the design's.
  EXPECT_LE(std::abs(c["periods_to_10pct_measured"].get<int>() -
                     j["design"]["repetitive"]["periods_to_10pct"].get<int>()),
            2);
  // Test D: 40 -> 50 rpm; N by hand from (5.33): floor(60 / (40 0.02)) = 75, floor(60 / (50
  // 0.02)) = 60; the delay line for 20 rpm: 150. One redesign in the loop, the plug-in absorbs
  // the disturbance at the new period again (the periodic part below 1 rpm, as before the
  // change), the mean on the new reference.
  const nlohmann::json& td = j["test_d"];
  EXPECT_TRUE(td["completed"].get<bool>());
  EXPECT_EQ(td["period_samples_before"].get<int>(), 75);
  EXPECT_EQ(td["period_samples_after"].get<int>(), 60);
  EXPECT_EQ(td["max_period_samples"].get<int>(), 150);
  EXPECT_EQ(td["redesigns"].get<int>(), 1);
  EXPECT_LT(td["periodic_variation_before_rpm"].get<double>(), 1.0);
  EXPECT_LT(td["periodic_variation_after_rpm"].get<double>(), 1.0);
  EXPECT_NEAR(td["mean_cadence_after_rpm"].get<double>(), 50.0, 0.5);
  EXPECT_TRUE(std::filesystem::exists(out + "/logs/test_d.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/logs/test_c.csv"));
  std::ifstream summary(out + "/summary.json");
  EXPECT_EQ(nlohmann::json::parse(summary), j);
}

TEST(MotorCadenceSession, RefusesHardwareDevicesBeforeAnythingRuns) {
  SessionRequest request;
  request.config_path = "examples/motor_cadence.toml";
  request.out_dir = fesctl::test::fresh_output_dir("motor_cadence_hw").string();
  request.devices = "rehastim2:/dev/null";
  EXPECT_THROW(motor_cadence_session().run(request), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(request.out_dir + "/summary.json"));
}

}  // namespace
}  // namespace fesctl::sessions
