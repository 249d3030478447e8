#include "fesctl/model/periodogram.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace fesctl::model {
namespace {

constexpr double kPi = std::numbers::pi;

// A cadence record with a ripple at once and twice the crank frequency, as in thesis
// Fig. 4.18: 50 rpm mean, a drift of 0.02 rpm/s, 3 rpm at w1 and 1.5 rpm at 2 w1, where
// w1 = 50 rpm = 2 pi 50/60 rad/s. Ts = 0.05 s and N = 1200 (60 s) put w1 on bin 50 and 2 w1
// on bin 100 exactly (bin spacing 2 pi / (N Ts) = 2 pi / 60 rad/s).
std::vector<double> ripple_record(double bin_offset = 0.0) {
  const double Ts = 0.05, w1 = 2 * kPi * (50.0 + bin_offset) / 60.0;
  std::vector<double> y;
  for (int k = 0; k < 1200; ++k) {
    const double t = k * Ts;
    y.push_back(50.0 + 0.02 * t + 3.0 * std::cos(w1 * t) + 1.5 * std::sin(2 * w1 * t + 0.4));
  }
  return y;
}

TEST(Periodogram, OnBinRippleGivesItsAmplitudesAtOnceAndTwiceTheCrankFrequency) {
  const Periodogram p = detrended_periodogram(ripple_record(), 0.05);
  ASSERT_EQ(p.omega_rad_s.size(), 601u);
  EXPECT_NEAR(p.omega_rad_s[1], 2 * kPi / 60.0, 1e-12);
  const double w1 = 2 * kPi * 50.0 / 60.0;  // 5.23599 rad/s
  const SpectralPeak a = largest_peak(p, 0.5 * w1, 1.5 * w1);
  const SpectralPeak b = largest_peak(p, 1.5 * w1, 2.5 * w1);
  EXPECT_EQ(a.bin, 50u);
  EXPECT_EQ(b.bin, 100u);
  EXPECT_NEAR(a.omega_rad_s, w1, 1e-12);
  EXPECT_NEAR(b.omega_rad_s, 2 * w1, 1e-12);
  // By hand: an on-bin cosine A has DFT magnitude N A / 2 -> amplitude A. The line fit
  // also removes the sinusoid's projection on the centred ramp, |sum k e^{i a k}| / sum
  // (k - kbar)^2 = (N / (2 sin(a/2))) / (N^3/12) per unit amplitude, whose DFT at the same
  // bin is below 2.5e-4 A here (a = 2 pi 50 / 1200): tolerance 1e-3 A.
  EXPECT_NEAR(a.bin_amplitude, 3.0, 3e-3);
  EXPECT_NEAR(b.bin_amplitude, 1.5, 1.5e-3);
  EXPECT_NEAR(a.amplitude, 3.0, 3e-3);  // neighbours hold (almost) nothing
  EXPECT_TRUE(a.local_maximum);
  EXPECT_TRUE(b.local_maximum);
  // The drift is gone: left in, 0.02 rpm/s over 60 s would show about slope T / pi = 0.38 rpm
  // at bin 1. What remains there is the ramp the line fit took from the ripple (the sine's
  // projection, cot(a/2) N / 2 / (N^3/12) per unit amplitude, about 2e-5 rpm per sample
  // here), whose bin-1 amplitude c N / pi is about 0.013 rpm.
  EXPECT_LT(p.amplitude[1], 0.02);
  EXPECT_LT(p.amplitude[0], 1e-9);
}

TEST(Periodogram, PowersSumToTheDetrendedMeanSquare) {
  // Parseval: (3^2 + 1.5^2) / 2 = 5.625 rpm^2 (up to the ramp projection above, < 1e-3 rel.)
  const Periodogram p = detrended_periodogram(ripple_record(), 0.05);
  double sum = 0.0;
  for (const double w : p.power) sum += w;
  EXPECT_NEAR(sum, 5.625, 5.625e-3);
}

TEST(Periodogram, HalfBinOffsetLeaksAsTheDirichletKernelSays) {
  // A sinusoid half-way between two bins: each neighbour holds sinc(1/2) = 2/pi = 0.6366 of
  // the amplitude; the bins at offsets 0.5, 1.5, 2.5 hold sinc^2 = 0.4053, 0.0450, 0.0162 of
  // the power, so the 5 bins of the band (-2.5 .. 1.5 around the largest) hold 0.9168 of it
  // and the band amplitude is sqrt(0.9168) = 0.9575 A (finite-N kernel: error O(1/N^2)).
  const Periodogram p = detrended_periodogram(ripple_record(0.5), 0.05);
  const double w1 = 2 * kPi * 50.5 / 60.0;
  const SpectralPeak a = largest_peak(p, 0.5 * w1, 1.5 * w1);
  EXPECT_TRUE(a.bin == 50u || a.bin == 51u) << a.bin;
  EXPECT_NEAR(a.bin_amplitude, 3.0 * 2.0 / kPi, 0.02);
  EXPECT_NEAR(a.amplitude, 3.0 * 0.9575, 0.03);
}

TEST(Periodogram, BadInputIsRefused) {
  EXPECT_THROW((void)detrended_periodogram(std::vector<double>{1, 2, 3}, 0.05), std::invalid_argument);
  EXPECT_THROW((void)detrended_periodogram(std::vector<double>{1, 2, 3, 4}, 0.0), std::invalid_argument);
  EXPECT_THROW((void)detrended_periodogram(std::vector<double>{1, 2, NAN, 4}, 0.05), std::invalid_argument);
  const Periodogram p = detrended_periodogram(std::vector<double>{1, 2, 3, 5}, 1.0);
  EXPECT_THROW((void)largest_peak(p, 100.0, 200.0), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::model
