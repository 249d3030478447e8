#include "fesctl/sessions/isotonic_evaluation.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace fesctl::sessions {
namespace {

/// A Test CT record whose cadence follows the reference through a first-order lag
/// (tau = 1 s: 10-90 % rise time tau ln 9 = 2.197 s), plus a 2 rpm ripple at the crank
/// frequency and a pulse width with a 3 us ripple and a fatigue ramp of 6 us/min.
TestRecord ct_record(const IsotonicConfig& cfg) {
  TestRecord r;
  r.loop.stop_reason = runtime::StopReason::end_of_test;
  const double Ts = cfg.Ts_s(), tau = 1.0;
  const double a = std::exp(-Ts / tau);
  double x = cfg.ct.reference_rpm.initial(), theta = 0.0;
  for (double t = 0.0; t <= cfg.ct.duration_s + 1e-9; t += Ts) {
    const double ref = cfg.ct.reference_rpm.value_at(t);
    r.t_s.push_back(t);
    r.reference_rpm.push_back(ref);
    r.angle_rad.push_back(std::fmod(theta, 2 * M_PI));
    r.cadence_rpm.push_back(x + 2.0 * std::cos(theta));
    r.pulse_width_us.push_back(250.0 + 0.1 * t + 3.0 * std::sin(theta));
    r.resistance.push_back(1.0);
    theta += x * 2 * M_PI / 60.0 * Ts;
    x = a * x + (1 - a) * ref;
  }
  return r;
}

TEST(IsotonicEvaluation, TrackingMetricsOfAKnownResponse) {
  IsotonicConfig cfg;
  cfg.subject = "S1";
  const TestRecord r = ct_record(cfg);
  const nlohmann::json j = evaluate_tracking(r, cfg);
  ASSERT_EQ(j["rise_times_s"].size(), 4u);  // 50->60, 60->40, 40->60, 60->50
  // hand: tau ln 9 = 2.197 s (one sample of interpolation error)
  EXPECT_NEAR(j["rise_time_s"].get<double>(), 2.197, 0.05);
  EXPECT_LT(j["steady_state_error_rpm"].get<double>(), 0.05);  // settled after 15 s
  EXPECT_NEAR(j["pulse_width_range_us"][0].get<double>(), 250.0 + 0.2 - 3.0, 0.1);
  // the same reference later needs more: 50 rpm at 0-15 s and 75-90 s: 75 s * 0.1 us/s;
  // 60 rpm at 15-35 s and 55-75 s: 40 s * 0.1 us/s (the ripple averages out to 0.15 us)
  ASSERT_EQ(j["pulse_width_at_same_reference"].size(), 2u);
  EXPECT_NEAR(j["pulse_width_at_same_reference"][0]["rise_us"].get<double>(), 7.5, 0.15);
  EXPECT_NEAR(j["pulse_width_at_same_reference"][1]["rise_us"].get<double>(), 4.0, 0.15);
  EXPECT_TRUE(j["completed"].get<bool>());
  EXPECT_EQ(j["stop_reason"], "end_of_test");
}

TEST(IsotonicEvaluation, RippleAmplitudesAndDisturbanceDeviation) {
  IsotonicConfig cfg;
  cfg.subject = "S1";
  TestRecord r = ct_record(cfg);
  // a Test DR at 50 rpm: a 3 rpm dip during 20-40 s (the resistance step), ripple as above
  cfg.dr.duration_s = cfg.ct.duration_s;
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    const double t = r.t_s[k];
    const double dip = (t >= 20.0 && t < 40.0) ? -3.0 * std::exp(-(t - 20.0)) : 0.0;
    r.reference_rpm[k] = 50.0;
    r.cadence_rpm[k] = 50.0 + dip + 2.0 * std::cos(r.angle_rad[k]);
  }
  const nlohmann::json rip = evaluate_ripple(r, cfg);
  EXPECT_EQ(rip["window_s"][0].get<double>(), 5.0);
  EXPECT_EQ(rip["window_s"][1].get<double>(), 20.0);  // the first resistance step
  EXPECT_NEAR(rip["cadence_rpm"].get<double>(), 2.0, 0.02);
  EXPECT_NEAR(rip["pulse_width_us"].get<double>(), 3.0, 0.02);
  const nlohmann::json dr = evaluate_rejection(r, cfg);
  // the smoothed dip: close to 3 rpm (the average over one revolution flattens it a bit)
  EXPECT_GT(dr["max_deviation_rpm"].get<double>(), 2.0);
  EXPECT_LT(dr["max_deviation_rpm"].get<double>(), 3.05);
}

}  // namespace
}  // namespace fesctl::sessions
