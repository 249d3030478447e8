#include "fesctl/ident/prbs.hpp"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

namespace fesctl::ident {
namespace {

TEST(Prbs, EveryRegisterGivesAMaximumLengthSequence) {
  // Property of a maximal LFSR: period 2^n - 1 (no earlier repeat of the n-bit state
  // window) and 2^(n-1) ones per period.
  for (int n = 2; n <= 20; ++n) {
    const std::vector<int> bits = maximum_length_sequence(n);
    const std::size_t period = (std::size_t{1} << n) - 1;
    ASSERT_EQ(bits.size(), period);
    EXPECT_EQ(std::accumulate(bits.begin(), bits.end(), 0), 1 << (n - 1)) << "n = " << n;
    // Every nonzero n-bit window appears exactly once per period.
    std::vector<char> seen(period + 1, 0);
    const std::size_t mask = period;  // 2^n - 1
    std::size_t w = 0;
    for (int j = 0; j < n - 1; ++j) w = (w << 1) | static_cast<std::size_t>(bits[static_cast<std::size_t>(j)]);
    int repeats = 0;
    for (std::size_t i = 0; i < period; ++i) {
      w = ((w << 1) | static_cast<std::size_t>(bits[(i + static_cast<std::size_t>(n) - 1) % period])) & mask;
      ASSERT_GT(w, 0u);
      if (seen[w]++) ++repeats;
    }
    EXPECT_EQ(repeats, 0) << "n = " << n;
  }
}

TEST(Prbs, ThesisTestPrbsHoldsFiftySamplesAroundFortyPercent) {
  // Schauer thesis §5.7.2: period 2000, constant >= 50 samples, mean 40 %, amplitude 10 %.
  PrbsOptions o;
  o.samples = 4000;
  o.period_samples = 2000;
  o.hold_samples = 50;
  o.mean = 40.0;
  o.amplitude = 10.0;
  const std::vector<double> u = prbs(o);
  ASSERT_EQ(u.size(), 4000u);
  for (double v : u) EXPECT_TRUE(v == 30.0 || v == 50.0) << v;
  for (std::size_t k = 0; k < 2000; ++k) EXPECT_EQ(u[k], u[k + 2000]);
  // Runs are whole multiples of the hold inside a period.
  std::size_t run = 1;
  for (std::size_t k = 1; k < 2000; ++k) {
    if (u[k] == u[k - 1]) {
      ++run;
    } else {
      EXPECT_EQ(run % 50, 0u) << "run ending at " << k;
      run = 1;
    }
  }
  const double mean = std::accumulate(u.begin(), u.end(), 0.0) / 4000.0;
  // 40 bits of a 63-bit MLS: the mean is 40 +- 10 * |ones - zeros| / 40.
  EXPECT_NEAR(mean, 40.0, 10.0 * 8.0 / 40.0);
}

TEST(Prbs, SpectrumBandwidthMatchesTheSincLaw) {
  // Hand: sinc^2(x) = 1/2 at x = 1.39156, so omega_3dB = 2 * 1.39156 / (H Ts).
  PrbsOptions o;
  o.samples = 16383 * 2;
  o.hold_samples = 4;
  o.seed = 7;
  const std::vector<double> u = prbs(o);
  const double Ts = 0.05;
  const SpectrumCheck s = check_spectrum(u, Ts, 4, 5.0, 256);
  EXPECT_NEAR(s.theoretical_bandwidth_rad_s, 2.7831 / (4 * Ts), 1e-12);
  EXPECT_NEAR(s.measured_bandwidth_rad_s, s.theoretical_bandwidth_rad_s, 0.15 * s.theoretical_bandwidth_rad_s);
  EXPECT_TRUE(s.passed);
  EXPECT_FALSE(check_spectrum(u, Ts, 4, 30.0, 256).passed);
}

TEST(Prbs, ValidateNamesTheField) {
  PrbsOptions o;
  o.hold_samples = 0;
  EXPECT_THROW(prbs(o), std::invalid_argument);
  o.hold_samples = 1500;
  EXPECT_THROW(prbs(o), std::invalid_argument);
  o.hold_samples = 1;
  o.amplitude = -1;
  EXPECT_THROW(prbs(o), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ident
