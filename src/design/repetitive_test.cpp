#include "fesctl/design/repetitive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fesctl/design/design.hpp"
#include "fesctl/design/design_test_support.hpp"
#include "fesctl/design/polynomial_tools.hpp"

namespace fesctl::design {
namespace {

using namespace fesctl::design::testing;

// Designed once per filter and shared by the tests (a plug-in loop has ~85 poles).
const Design& motor_with_plugin(QFilter q) {
  auto make = [](QFilter filter) {
    DesignSpec s = motor_spec();
    RepetitiveSpec r;
    r.period_samples = 75;  // thesis (5.33): floor(1/((40/60) 0.02)) = 75
    r.gain = 0.2;
    r.q_filter = filter;
    s.repetitive = r;
    return design_controller(motor_plant(), s);
  };
  static const Design unity = make(QFilter::unity);
  static const Design fir3 = make(QFilter::fir3);
  return q == QFilter::unity ? unity : fir3;
}

TEST(Repetitive, PeriodFromCadenceIsThesis533) {
  // (5.33) N = floor(1/(omega_r t_s)) with omega_r = 40 rpm = 2/3 rev/s, t_s = 0.02 s.
  EXPECT_EQ(static_cast<int>(std::floor(1.0 / ((40.0 / 60.0) * 0.02))), 75);
}

TEST(Repetitive, UnityFilterRejectsEveryHarmonic) {
  const Design& d = motor_with_plugin(QFilter::unity);
  ASSERT_TRUE(d.repetitive);
  const ClosedLoop loop(d.plant, d.rst);
  // (2.64): S = 0 and (2.65): T = 1 at w_i = 2 pi i/(N Ts), i = 0.. N/2; thesis §5.7 names
  // 4.18 rad/s (cadence) and 8.36 rad/s (twice the cadence).
  for (int i = 1; i <= 37; ++i) {
    const double w = 2.0 * std::numbers::pi * i / (75 * 0.02);
    const FrequencyPoint f = loop.at(w);
    EXPECT_NEAR(std::abs(f.S), 0.0, 1e-8) << "harmonic " << i;
    EXPECT_NEAR(std::abs(f.T - 1.0), 0.0, 1e-8) << "harmonic " << i;
  }
  EXPECT_NEAR(2.0 * std::numbers::pi / 1.5, 4.18879, 1e-5);
  EXPECT_TRUE(d.analysis->stable);
}

TEST(Repetitive, CombinedRstEqualsThesis264) {
  // (2.73)-(2.75) assembled, compared with (2.64)/(2.65) built from the pieces directly.
  const Design& d = motor_with_plugin(QFilter::fir3);
  const RepetitiveController& rc = *d.repetitive;
  const ClosedLoop loop(d.plant, d.rst);
  const double Ts = 0.02;
  for (double w : {0.3, 4.18879, 10.0, 55.5, 120.0}) {
    const auto A = d.plant.A().at_frequency(w, Ts);
    const auto Bd = d.plant.delayed_numerator().at_frequency(w, Ts);
    const auto R0 = d.R0().at_frequency(w, Ts), S0 = d.S0().at_frequency(w, Ts);
    const auto Arc = rc.A_rc.at_frequency(w, Ts), Brc = rc.B_rc.at_frequency(w, Ts);
    const auto den = R0 * A * Arc + Bd * S0 * (Arc + Brc);
    const auto S264 = Arc * R0 * A / den;
    const auto T265 = Bd * (Arc + Brc) * S0 / den;
    EXPECT_NEAR(std::abs(loop.at(w).S - S264), 0.0, 1e-10) << w;
    EXPECT_NEAR(std::abs(loop.at(w).T - T265), 0.0, 1e-10) << w;
  }
  // b by (2.63) bounds |B_p-|^2 on the unit circle (the condition (2.62) with >=).
  for (int i = 0; i <= 100; ++i) {
    const double w = std::numbers::pi / Ts * i / 100.0;
    EXPECT_LE(std::norm(rc.B_p_minus.at_frequency(w, Ts)), rc.b * (1 + 1e-12));
  }
}

TEST(Repetitive, StabilityTest268) {
  // fir3: |Q| = (1 + cos w)/2 and with the nominal model LHS = |1 - k_r |B_p-|^2/b|: the worst
  // point is w = 0 where |B_p-(1)|^2 = b (all coefficients of B_p- have one sign) -> 1 - k_r.
  const Design& fir = motor_with_plugin(QFilter::fir3);
  ASSERT_TRUE(fir.analysis->repetitive_stability);
  EXPECT_TRUE(fir.analysis->repetitive_stability->stable);
  EXPECT_NEAR(fir.analysis->repetitive_stability->worst_ratio, 0.8, 1e-9);
  // Q = 1: the Nyquist zero of S̄_d = 1 + q^-1 is a zero of B_p- on the unit circle, so LHS = 1
  // at w = pi: (2.68) holds only with equality there (marginal; thesis claims LHS < 1).
  const Design& uni = motor_with_plugin(QFilter::unity);
  EXPECT_FALSE(uni.analysis->repetitive_stability->stable);
  EXPECT_NEAR(uni.analysis->repetitive_stability->worst_ratio, 1.0, 1e-9);
  EXPECT_NEAR(uni.analysis->repetitive_stability->w_worst_rad_s, std::numbers::pi / 0.02, 1e-6);
  // Modelling error: a cyclist whose plant has 1.7x the gain and an extra pole. The fir3
  // filter keeps (2.68) (Fig. 2.6: "the stability region is extremely large"), and the
  // closed loop with the true plant is indeed stable.
  const model::TransferFunction truth(poly::Polynomial{0.3217 * 1.7}, poly::Polynomial{1.0, -0.4576} *
                                                                           poly::Polynomial{1.0, -0.3},
                                      3, 0.02);
  const RepetitiveStability s = repetitive_stability(*fir.repetitive, truth, fir.R0(), fir.S0());
  EXPECT_TRUE(s.stable) << s.worst_ratio;
  EXPECT_TRUE(ClosedLoop(truth, fir.rst).stable());
}

TEST(Repetitive, PeriodsToTenPercent) {
  // Per period the harmonic error contracts by |Q (1 - k_r |B_p-|^2/b)| (nominal model):
  // 0.8 at low frequency for k_r = 0.2, so 0.8^p < 0.1 needs p >= 10.3 periods (hand), plus
  // the transient of the feedback loop.
  const Design& d = motor_with_plugin(QFilter::fir3);
  ASSERT_TRUE(d.analysis->periods_to_10pct);
  EXPECT_GE(*d.analysis->periods_to_10pct, 11);
  EXPECT_LE(*d.analysis->periods_to_10pct, 14);
  // A larger gain is faster (thesis §2.4: "an increase in k_r gives faster rejection").
  DesignSpec s = motor_spec();
  s.repetitive = RepetitiveSpec{};
  s.repetitive->period_samples = 75;
  s.repetitive->gain = 0.5;
  s.repetitive->q_filter = QFilter::fir3;
  const Design fast = design_controller(motor_plant(), s);
  ASSERT_TRUE(fast.analysis->periods_to_10pct);
  EXPECT_LT(*fast.analysis->periods_to_10pct, *d.analysis->periods_to_10pct);
}

TEST(Repetitive, RejectsTooShortPeriodAndBadGain) {
  DesignSpec s = motor_spec();
  s.repetitive = RepetitiveSpec{};
  s.repetitive->period_samples = 3;  // < nk + deg B_p- + 1
  s.repetitive->q_filter = QFilter::fir3;
  EXPECT_THROW(synthesize(motor_plant(), s), std::invalid_argument);
  s.repetitive->period_samples = 75;
  s.repetitive->gain = 2.0;
  EXPECT_THROW(synthesize(motor_plant(), s), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::design
