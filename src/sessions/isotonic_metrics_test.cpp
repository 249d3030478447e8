#include "fesctl/sessions/isotonic_metrics.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace fesctl::sessions {
namespace {

TEST(RiseTime, FirstOrderStepIsTauLn9) {
  // hand: y = 1 - exp(-t/tau) crosses 0.1 at tau ln(10/9), 0.9 at tau ln 10 -> tau ln 9.
  // The seed's M1 pole 0.985 at Ts = 0.05 s: tau = -Ts/ln 0.985 = 3.3083 s -> 7.27 s,
  // Table 2 prints 7.29 s.
  const double Ts = 0.05, a = 0.985;
  const double tau = -Ts / std::log(a);
  std::vector<double> t, y;
  double x = 0.0;
  for (int k = 0; k < 600; ++k) {
    t.push_back(k * Ts);
    y.push_back(x);
    x = a * x + (1 - a);  // x(k+1) = a x(k) + (1-a) u, unit step at k = 0
  }
  EXPECT_NEAR(rise_time_10_90(t, y, 0.0, 0.0, 1.0, 30.0), tau * std::log(9.0), 1e-3);
  EXPECT_NEAR(tau * std::log(9.0), 7.27, 0.01);
  // a downward step, shifted and scaled: 60 -> 40 rpm at t = 1 s
  std::vector<double> down(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) down[k] = t[k] < 1.0 ? 60.0 : 60.0 - 20.0 * y[k - 20];
  EXPECT_NEAR(rise_time_10_90(t, down, 1.0, 60.0, 40.0, 30.0), tau * std::log(9.0), 1e-3);
  // never reaching 90 % in the window
  EXPECT_TRUE(std::isnan(rise_time_10_90(t, y, 0.0, 0.0, 1.0, 5.0)));
  // already beyond the 10 % level at the step: not measurable
  EXPECT_TRUE(std::isnan(rise_time_10_90(t, y, 10.0, 0.0, 1.0, 30.0)));
}

TEST(CrankHarmonic, RecoversTheRippleAmplitudeUnderTrendAndNoise) {
  // cadence wandering between 45 and 55 rpm, ripple 2.5 rpm at the crank frequency with a
  // phase, fatigue trend, white noise; the fit must return 2.5 to within the noise
  std::mt19937 gen(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<double> t, theta, y;
  double th = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double tk = 0.05 * k;
    const double v_rpm = 50.0 + 5.0 * std::sin(0.2 * tk);
    t.push_back(tk);
    theta.push_back(std::fmod(th, 2 * M_PI));
    y.push_back(v_rpm * 0 + 50.0 - 0.1 * tk + 2.5 * std::cos(th - 0.7) + noise(gen));
    th += v_rpm * 2 * M_PI / 60.0 * 0.05;
  }
  EXPECT_NEAR(crank_harmonic_amplitude(t, theta, y, 0, y.size()), 2.5, 0.1);
  // no ripple -> (close to) zero
  std::vector<double> flat(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) flat[k] = 3.0 + 0.2 * t[k];
  EXPECT_NEAR(crank_harmonic_amplitude(t, theta, flat, 0, y.size()), 0.0, 1e-9);
  EXPECT_THROW(crank_harmonic_amplitude(t, theta, y, 0, 5), std::invalid_argument);
  // the second harmonic of a signal that has none is small; of 1.2 cos(2 theta) it is 1.2
  EXPECT_LT(crank_harmonic_amplitude(t, theta, y, 0, y.size(), 2), 0.1);
  std::vector<double> second(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) second[k] = 1.2 * std::cos(2.0 * theta[k] + 0.3);
  EXPECT_NEAR(crank_harmonic_amplitude(t, theta, second, 0, y.size(), 2), 1.2, 1e-9);
}

TEST(RemoveCrankRipple, TakesTheHarmonicsOutAndLeavesTheStep) {
  // a 20 rpm step at t = 10 s with 2 cos(theta) + 0.7 sin(2 theta) on top
  std::vector<double> theta, y, clean;
  double th = 0.0;
  for (int k = 0; k < 600; ++k) {
    const double t = 0.05 * k;
    const double v = t < 10.0 ? 40.0 : 60.0;
    theta.push_back(std::fmod(th, 2 * M_PI));
    clean.push_back(v);
    y.push_back(v + 2.0 * std::cos(th) + 0.7 * std::sin(2.0 * th));
    th += v * 2 * M_PI / 60.0 * 0.05;
  }
  const std::vector<double> r = remove_crank_ripple(theta, y, 25, 2);
  double worst = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) worst = std::max(worst, std::abs(r[k] - clean[k]));
  EXPECT_LT(worst, 0.05);
  EXPECT_THROW(remove_crank_ripple(theta, y, 25, 0), std::invalid_argument);
}

TEST(Metrics, MovingAverageRmsAndIndex) {
  const std::vector<double> y = {1, 2, 3, 4, 5};
  const std::vector<double> m = centred_moving_average(y, 3);
  EXPECT_EQ(m, (std::vector<double>{1, 2, 3, 4, 5}));  // linear data is kept
  const std::vector<double> s = {0, 3, 0, 3, 0};
  EXPECT_DOUBLE_EQ(centred_moving_average(s, 3)[2], 2.0);
  EXPECT_THROW(centred_moving_average(y, 2), std::invalid_argument);
  const std::vector<double> z(5, 0.0);
  EXPECT_DOUBLE_EQ(rms_difference(y, z, 0, 5), std::sqrt(55.0 / 5.0));
  const std::vector<double> t = {0.0, 0.05, 0.1, 0.15};
  EXPECT_EQ(index_at(t, 0.1), 2u);
  EXPECT_EQ(index_at(t, 0.11), 3u);
  EXPECT_EQ(index_at(t, 1.0), 4u);
}

}  // namespace
}  // namespace fesctl::sessions
