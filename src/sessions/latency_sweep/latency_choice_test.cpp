// Evaluation of a latency-sweep trial and the choice of T_L; golden values by hand.
#include "fesctl/sessions/latency_sweep/latency_choice.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace fesctl::sessions {
namespace {

LatencyPoint point(double latency_ms, double mean, double ripple, bool completed = true) {
  LatencyPoint p;
  p.latency_ms = latency_ms;
  p.mean_cadence_rpm = mean;
  p.ripple_rpm = ripple;
  p.completed = completed;
  return p;
}

TEST(LatencyChoice, LeastRippleWithinTheToleranceOfTheTopCadence) {
  // top 50 rpm; 5 %: candidates >= 47.5 rpm: 110 (48, 2.0), 130 (50, 1.5), 150 (49, 1.2)
  const std::vector<LatencyPoint> pts{point(90, 45, 0.5),  point(110, 48, 2.0), point(130, 50, 1.5),
                                      point(150, 49, 1.2), point(170, 46, 0.8), point(190, 60, 0.1, false)};
  const auto chosen = choose_latency(pts, 0.05);
  ASSERT_TRUE(chosen.has_value());
  EXPECT_DOUBLE_EQ(pts[*chosen].latency_ms, 150.0);
  EXPECT_DOUBLE_EQ(pts[*choose_latency(pts, 0.0)].latency_ms, 130.0);  // only the top
  EXPECT_FALSE(choose_latency({point(100, 50, 1, false)}, 0.05).has_value());
}

TEST(LatencyChoice, SteadyCadenceMeanRippleAndHarmonics) {
  // cadence 45 + 3 cos(theta) + 1 sin(2 theta) at a constant 45 rpm over whole revolutions:
  // mean 45, std sqrt(3^2/2 + 1^2/2) = sqrt(5) rpm, harmonic amplitudes 3 and 1 (by hand)
  std::vector<double> t, angle, cadence;
  const double w = 45.0 * 2.0 * std::numbers::pi / 60.0;
  const double revolution_s = 60.0 / 45.0;
  for (int k = 0; k < 2000; ++k) {
    const double tk = 0.01 * k;
    t.push_back(tk);
    const double th = std::fmod(w * tk, 2.0 * std::numbers::pi);
    angle.push_back(th);
    cadence.push_back(tk < 5.0 ? 10.0 : 45.0 + 3.0 * std::cos(th) + std::sin(2.0 * th));
  }
  // evaluate from 5 s over a whole number of revolutions: 10 revolutions = 13.333 s
  const std::size_t last = static_cast<std::size_t>(std::lround((5.0 + 10 * revolution_s) / 0.01));
  t.resize(last);
  angle.resize(last);
  cadence.resize(last);
  LatencyPoint p;
  evaluate_steady_cadence(t, angle, cadence, 5.0, p);
  EXPECT_NEAR(p.mean_cadence_rpm, 45.0, 2e-3);
  EXPECT_NEAR(p.ripple_rpm, std::sqrt(5.0), 2e-3);
  // the fit carries a constant and a linear trend besides the harmonic (signal_metrics.hpp):
  // over 10 sampled revolutions they take up to 1 % of the amplitudes
  EXPECT_NEAR(p.first_harmonic_rpm, 3.0, 0.01 * 3.0);
  EXPECT_NEAR(p.second_harmonic_rpm, 1.0, 0.01 * 1.0);
  EXPECT_THROW(evaluate_steady_cadence(t, angle, cadence, 1e6, p), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::sessions
