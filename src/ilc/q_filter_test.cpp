#include "fesctl/ilc/q_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace fesctl::ilc {
namespace {

TEST(QFilter, ButterworthMatchesOctaveButter) {
  // Octave: pkg load signal; [b, a] = butter(2, 5/25)
  const DigitalFilter f2 = butterworth_lowpass(2, 5.0, 50.0);
  ASSERT_EQ(f2.b.size(), 3u);
  ASSERT_EQ(f2.a.size(), 3u);
  EXPECT_NEAR(f2.b[0], 6.745527388907188e-02, 1e-14);
  EXPECT_NEAR(f2.b[1], 1.349105477781438e-01, 1e-14);
  EXPECT_NEAR(f2.b[2], 6.745527388907188e-02, 1e-14);
  EXPECT_NEAR(f2.a[0], 1.0, 1e-15);
  EXPECT_NEAR(f2.a[1], -1.142980502539901, 1e-13);
  EXPECT_NEAR(f2.a[2], 0.412801598096189, 1e-13);
  // Octave: [b, a] = butter(4, 8/25)
  const DigitalFilter f4 = butterworth_lowpass(4, 8.0, 50.0);
  EXPECT_NEAR(f4.b[2], 1.372212462977458e-01, 1e-13);
  EXPECT_NEAR(f4.a[1], -1.411983501196578, 1e-12);
  EXPECT_NEAR(f4.a[2], 1.122766080821219, 1e-12);
  EXPECT_NEAR(f4.a[3], -4.080709518802399e-01, 1e-12);
  EXPECT_NEAR(f4.a[4], 6.321169571625364e-02, 1e-12);
}

TEST(QFilter, ZeroPhaseImpulseMatchesOctaveFiltfilt) {
  // Octave: x = [zeros(1,200) 1 zeros(1,200)]; y = filtfilt(b, a, x); y(201:208)
  // with [b, a] = butter(2, 5/25).
  const std::vector<double> q = zero_phase_impulse_response(butterworth_lowpass(2, 5.0, 50.0), 7);
  const double octave[] = {2.142548743650245e-01, 1.898998458757513e-01, 1.331572807089855e-01,
                           7.380521576587279e-02, 2.939038433133110e-02, 3.125725236879348e-03,
                           -8.559754618584655e-03, -1.107393700856151e-02};
  for (int d = 0; d < 8; ++d) EXPECT_NEAR(q[static_cast<std::size_t>(d)], octave[d], 1e-12) << d;
  // butter(4, 8/25): y4(201:203)
  const std::vector<double> q4 = zero_phase_impulse_response(butterworth_lowpass(4, 8.0, 50.0), 2);
  EXPECT_NEAR(q4[0], 3.235020623504278e-01, 1e-12);
  EXPECT_NEAR(q4[1], 2.657396721244435e-01, 1e-12);
  EXPECT_NEAR(q4[2], 1.330427715651181e-01, 1e-12);
}

TEST(QFilter, QMatrixIsSymmetricToeplitzWithUnitDcGainInTheMiddle) {
  const int n = 40;
  const Eigen::MatrixXd Q = zero_phase_q_filter(n);
  EXPECT_TRUE(Q.isApprox(Q.transpose(), 0.0));
  for (int i = 1; i < n; ++i)
    for (int l = 1; l < n; ++l) EXPECT_EQ(Q(i, l), Q(i - 1, l - 1));
  // Full-length zero-phase response sums to |H(1)|^2 = 1 (Octave: sum(y) = 1); the
  // middle row of a 40-sample Q already holds all but a tiny tail.
  EXPECT_NEAR(Q.row(n / 2).sum(), 1.0, 1e-3);
  // The truncated edge row keeps about q(0)/2 + 1/2 of the DC gain.
  EXPECT_NEAR(Q.row(0).sum(), 0.5 + 0.5 * Q(0, 0), 1e-4);
}

TEST(QFilter, QHasZeroPhase) {
  // The symmetric impulse response q(d) = q(-d) has a real, non-negative spectrum
  // |H(e^{jw})|^2: no phase shift at any frequency.
  const DigitalFilter f = butterworth_lowpass(2, 5.0, 50.0);
  const std::vector<double> q = zero_phase_impulse_response(f, 200);
  for (double f_hz : {0.5, 2.0, 5.0, 10.0, 20.0}) {
    const double w = 2.0 * std::numbers::pi * f_hz / 50.0;
    std::complex<double> Hq = q[0];
    for (int d = 1; d <= 200; ++d)
      Hq += q[static_cast<std::size_t>(d)] * 2.0 * std::cos(w * d);  // q(d) e^{-jwd} + q(-d) e^{jwd}
    std::complex<double> B = 0.0, A = 0.0;
    for (std::size_t i = 0; i < f.b.size(); ++i) B += f.b[i] * std::polar(1.0, -w * static_cast<double>(i));
    for (std::size_t i = 0; i < f.a.size(); ++i) A += f.a[i] * std::polar(1.0, -w * static_cast<double>(i));
    EXPECT_NEAR(Hq.real(), std::norm(B / A), 1e-10) << f_hz;
    EXPECT_GE(Hq.real(), -1e-12);
  }
  // At the cutoff a Butterworth filter has |H|^2 = 1/2, so forwards-backwards gives 1/2.
  const double wc = 2.0 * std::numbers::pi * 5.0 / 50.0;
  double at_cutoff = q[0];
  for (int d = 1; d <= 200; ++d) at_cutoff += 2.0 * q[static_cast<std::size_t>(d)] * std::cos(wc * d);
  EXPECT_NEAR(at_cutoff, 0.5, 1e-10);
  // Zero phase in the time domain: Q maps a symmetric pulse to a pulse peaking at the
  // same sample.
  const Eigen::MatrixXd Q = zero_phase_q_filter(41);
  Eigen::VectorXd pulse = Eigen::VectorXd::Zero(41);
  for (int k = 15; k <= 25; ++k) pulse(k) = 1.0 - std::abs(k - 20) / 6.0;
  Eigen::Index peak = 0;
  (Q * pulse).maxCoeff(&peak);
  EXPECT_EQ(peak, 20);
}

TEST(QFilter, RowNormalisedEdgesKeepConstantProfiles) {
  QFilterOptions options;
  options.edge = QEdge::row_normalised;
  const Eigen::MatrixXd Q = zero_phase_q_filter(40, options);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(40);
  EXPECT_TRUE((Q * ones).isApprox(ones, 1e-12));
}

TEST(QFilter, OptionsAreValidatedByName) {
  QFilterOptions bad;
  bad.cutoff_hz = 30.0;
  try {
    bad.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cutoff_hz"), std::string::npos);
  }
  EXPECT_THROW(butterworth_lowpass(0, 5.0, 50.0), std::invalid_argument);
  EXPECT_TRUE(identity_q_filter(5).isIdentity());
}

}  // namespace
}  // namespace fesctl::ilc
