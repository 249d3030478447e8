#include "fesctl/control/repetitive_rst.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "allocation_counter.hpp"
#include "control_test_support.hpp"
#include "fesctl/control/rst.hpp"
#include "fesctl/design/design.hpp"

namespace fesctl::control {
namespace {

// The motor cadence controller of examples/design/motor_cadence_repetitive.toml (thesis §5.7,
// model (5.34)), with the period N as a parameter.
model::TransferFunction motor() { return test::motor_cadence_model(); }
design::DesignSpec motor_spec(int N) {
  design::DesignSpec s = test::motor_cadence_spec(N);
  s.u_min = 0.0;  // the duty cycle, %
  s.u_max = 100.0;
  return s;
}
RepetitiveRstLaw law_of(const design::Design& d) {
  return prepare_repetitive_rst_law(d.feedback_rst, *d.repetitive);
}

using test::Plant;  // control_test_support.hpp

// |a - b| relative to the output scale: the dense and the factored law sum the same terms in a
// different order, so they differ by rounding of the largest term (~1e-15 of the limits).
double rel_diff(double a, double b, double scale) {
  return std::abs(a - b) / std::max({std::abs(b), scale, 1.0});
}

// Each controller closes its own loop around its own copy of the plant; both get the same
// reference and the same measurement noise. (Driving both from one loop would compare the
// controllers in open loop, where their poles on the unit circle — the integrator and the
// plug-in's 1 - q^-L Q_c — integrate the rounding differences of the two summation orders
// without bound; in closed loop they stay at rounding level, which is what the run time sees.)
// Returns the largest relative difference of the two outputs.
double max_difference(const model::TransferFunction& g, Rst& dense, RepetitiveRst& fast, std::mt19937& rng,
                      std::size_t steps, double scale) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Plant pd(g), ps(g);
  double r = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < steps; ++k) {
    if (k % 97 == 0) r = scale * 0.5 * (1.0 + unit(rng));  // reference steps
    const double noise = 0.05 * scale * unit(rng) + 0.1 * scale * std::sin(0.3 * static_cast<double>(k));
    const double xd = pd.output(), xs = ps.output();
    const double ud = dense.step(r, xd + noise);
    const double us = fast.step(r, xs + noise);
    worst = std::max(worst, rel_diff(us, ud, scale));
    pd.advance(xd, ud);
    ps.advance(xs, us);
  }
  return worst;
}

TEST(RepetitiveRst, MatchesTheDenseLawOnRandomDesignsIncludingSaturation) {
  // Property: the factored law is (2.73)-(2.77) rewritten, so on any design and any input it
  // gives the dense control::Rst output to rounding. Random first-order plants, delays 1-3,
  // periods 8-120, both Q filters, random gains and limits tight enough to saturate.
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int designs = 0, saturating = 0;
  for (int trial = 0; trial < 200 && designs < 40; ++trial) {
    const double a1 = -(0.2 + 0.75 * U(rng)), b0 = 0.05 + U(rng);
    const int nk = 1 + static_cast<int>(3 * U(rng)) % 3;
    const model::TransferFunction g(poly::Polynomial{b0}, poly::Polynomial{1.0, a1}, nk, 0.02);
    design::DesignSpec s = motor_spec(8 + static_cast<int>(112 * U(rng)));
    s.repetitive->gain = 0.05 + 0.5 * U(rng);
    s.repetitive->q_filter = U(rng) < 0.5 ? design::QFilter::fir3 : design::QFilter::unity;
    s.reference_rise_time_s = 0.06 + 0.2 * U(rng);
    s.observer_rise_time_s = 0.05 + 0.15 * U(rng);
    const double scale = 1.0 + 50.0 * U(rng);
    s.u_min = -scale / b0 * U(rng);
    s.u_max = scale / b0 * (0.3 + U(rng));
    std::optional<design::Design> d;
    try {
      d = design::synthesize(g, s);
    } catch (const std::invalid_argument&) {
      continue;  // e.g. a period too short for the delay: not a design
    }
    // Only loops one would run: the plug-in's stability condition (2.68) holds (otherwise the
    // closed loop diverges and both outputs grow without bound).
    if (!design::repetitive_stability(*d->repetitive, g, d->R0(), d->S0(), 500).stable) continue;
    ++designs;
    Rst dense(d->rst);
    RepetitiveRst fast(law_of(*d));
    const double worst = max_difference(g, dense, fast, rng, 3000, scale);
    EXPECT_LE(worst, 1e-12) << "trial " << trial << ", N = " << s.repetitive->period_samples;
    EXPECT_EQ(fast.saturation_count(), dense.saturation_count()) << "trial " << trial;
    if (dense.saturation_count() > 0) ++saturating;
  }
  EXPECT_GE(designs, 30);
  EXPECT_GE(saturating, 5);  // anti-windup (2.76) is exercised, not only the linear law
}

TEST(RepetitiveRst, MotorExampleIsADelayLineAndShortFilters) {
  const design::Design d = design::synthesize(motor(), motor_spec(75));
  const RepetitiveRstLaw law = law_of(d);
  // Dense: 82 coefficients (the README's figure); factored: L = N - s_Q = 74 and
  // d = N - nk - deg B_p- - s_Q read from the delay line, every filter short.
  EXPECT_EQ(std::max({d.rst.R.size(), d.rst.S.size(), d.rst.T.size()}), 82);
  EXPECT_EQ(law.delay_z1, 74);
  EXPECT_EQ(law.delay_z2, 75 - 3 - d.repetitive->B_p_minus.degree() - 1);
  for (const auto* f : {&law.t1, &law.s1, &law.bp, &law.g, &law.a, &law.qc, &law.z2_e}) EXPECT_LE(f->n, 12u);
  Rst dense(d.rst);
  RepetitiveRst fast(law);
  std::mt19937 rng(7);
  EXPECT_LE(max_difference(motor(), dense, fast, rng, 5000, 50.0), 1e-12);
}

TEST(RepetitiveRst, ChangeOfNIsTheNewLawOnTheSameHistory) {
  // Bumpless here means: after set_law the output is what the new law gives for the signal
  // history the controller already has. The dense control::Rst keeps its histories across
  // set_parameters, so it is the reference: dense (sized for both) and structured switch
  // 75 -> 68 -> 80 at the same steps and must agree throughout.
  const design::Design d75 = design::synthesize(motor(), motor_spec(75));
  const design::Design d68 = design::synthesize(motor(), motor_spec(68));
  const design::Design d80 = design::synthesize(motor(), motor_spec(80));
  Rst dense(d75.rst, 100);
  RepetitiveRst fast(law_of(d75), 80);
  const RepetitiveRstLaw l68 = law_of(d68), l80 = law_of(d80);
  EXPECT_TRUE(l68.same_signal_filters(law_of(d75)));  // only the delays change with N
  std::mt19937 rng(11);
  double worst = max_difference(motor(), dense, fast, rng, 700, 50.0);
  ASSERT_TRUE(dense.set_parameters(d68.rst));
  ASSERT_TRUE(fast.set_law(l68));
  worst = std::max(worst, max_difference(motor(), dense, fast, rng, 700, 50.0));
  ASSERT_TRUE(dense.set_parameters(d80.rst));
  ASSERT_TRUE(fast.set_law(l80));
  worst = std::max(worst, max_difference(motor(), dense, fast, rng, 700, 50.0));
  EXPECT_LE(worst, 1e-12);
  EXPECT_EQ(fast.period_samples(), 80);
}

// |a - b| <= tol (max |c|) for every coefficient, and the same lengths.
bool same_filter(const RepetitiveRstLaw::Filter& a, const RepetitiveRstLaw::Filter& b, double tol) {
  if (a.n != b.n) return false;
  double scale = 0.0;
  for (std::size_t i = 0; i < b.n; ++i) scale = std::max(scale, std::abs(b.c[i]));
  for (std::size_t i = 0; i < b.n; ++i)
    if (std::abs(a.c[i] - b.c[i]) > tol * std::max(scale, 1e-300)) return false;
  return true;
}

TEST(RepetitiveRstLaw, RedesignForANewPeriodEqualsTheFullDesign) {
  // Property: the law for N from the delays alone equals the law of the full design for N
  // (design::synthesize: feedback, plug-in (2.66), combined RST), on the motor design and
  // on random first-order plants, delays 1-3, both Q filters, random gains, for several N.
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 16; ++trial) {
    model::TransferFunction g = motor();
    design::DesignSpec s = motor_spec(75);
    if (trial > 0) {
      const int nk = 1 + trial % 3;
      g = model::TransferFunction(poly::Polynomial{0.05 + U(rng)},
                                  poly::Polynomial{1.0, -(0.2 + 0.75 * U(rng))}, nk, 0.02);
      s.repetitive->gain = 0.05 + 0.5 * U(rng);
      s.repetitive->q_filter = trial % 2 == 0 ? design::QFilter::fir3 : design::QFilter::unity;
      s.reference_rise_time_s = 0.06 + 0.2 * U(rng);
    }
    std::optional<RepetitiveRstLaw> designed;
    try {
      designed = law_of(design::synthesize(g, s));
    } catch (const std::invalid_argument&) {
      continue;  // e.g. rise-time polynomials too long for this plant: not a design
    }
    const RepetitiveRstLaw base = *designed;
    for (const int N : {12, 33, 50, 60, 68, 80, 100, 150}) {
      s.repetitive->period_samples = N;
      const RepetitiveRstLaw full = law_of(design::synthesize(g, s));
      const std::optional<RepetitiveRstLaw> fast = repetitive_rst_law_for_period(base, N);
      ASSERT_TRUE(fast.has_value()) << "trial " << trial << ", N = " << N;
      EXPECT_EQ(fast->period_samples, full.period_samples);
      EXPECT_EQ(fast->delay_z1, full.delay_z1) << "trial " << trial << ", N = " << N;
      EXPECT_EQ(fast->delay_z2, full.delay_z2) << "trial " << trial << ", N = " << N;
      for (const auto& [a, b] : {std::pair{&fast->t1, &full.t1},
                                 {&fast->s1, &full.s1},
                                 {&fast->bp, &full.bp},
                                 {&fast->g, &full.g},
                                 {&fast->a, &full.a},
                                 {&fast->qc, &full.qc},
                                 {&fast->z2_e, &full.z2_e}})
        EXPECT_TRUE(same_filter(*a, *b, 1e-12)) << "trial " << trial << ", N = " << N;
      EXPECT_EQ(fast->u_min, full.u_min);
      EXPECT_EQ(fast->u_max, full.u_max);
      ++compared;
    }
  }
  EXPECT_GE(compared, 6 * 8);
  // Too short for causality: d = N - nk - deg B_p- - s_Q < 0, which the full design refuses too.
  const RepetitiveRstLaw l75 = law_of(design::synthesize(motor(), motor_spec(75)));
  const int shortest = l75.period_samples - l75.delay_z2;  // d = 0
  EXPECT_TRUE(repetitive_rst_law_for_period(l75, shortest).has_value());
  EXPECT_FALSE(repetitive_rst_law_for_period(l75, shortest - 1).has_value());
  EXPECT_THROW(design::synthesize(motor(), motor_spec(shortest - 1)), std::invalid_argument);
  static_assert(noexcept(repetitive_rst_law_for_period(l75, 60)));
}

TEST(RepetitiveRst, ChangeOfNAtSteadyStateKeepsTheOutput) {
  // At y = r, u = u_ss the integrator in R1 and T1(1) = S1(1) make e1 = 0 and z1 = z2 = 0,
  // so every N keeps u = u_ss exactly: no bump at the switch.
  const design::Design d75 = design::synthesize(motor(), motor_spec(75));
  const design::Design d60 = design::synthesize(motor(), motor_spec(60));
  RepetitiveRst fast(law_of(d75), 80);
  const double u_ss = 40.0 / 0.3217 * (1.0 - 0.4576);  // plant gain b/(1 + a1): y = 40 rpm
  fast.reset(u_ss, 40.0, 40.0);
  for (int k = 0; k < 50; ++k) ASSERT_NEAR(fast.step(40.0, 40.0), u_ss, 1e-12 * u_ss);
  ASSERT_TRUE(fast.set_law(law_of(d60)));
  for (int k = 0; k < 200; ++k) ASSERT_NEAR(fast.step(40.0, 40.0), u_ss, 1e-12 * u_ss) << "k = " << k;
}

TEST(RepetitiveRst, LawOfAnotherLoopRecomputesTheStoredSignals) {
  // A law with other short filters (another gain k_r and Q) still continues from the same
  // r, y, u history: the stored e1, z1, z2 are recomputed, and dense and structured agree.
  const design::Design a = design::synthesize(motor(), motor_spec(75));
  design::DesignSpec s = motor_spec(70);
  s.repetitive->gain = 0.35;
  s.repetitive->q_filter = design::QFilter::unity;
  s.reference_rise_time_s = 0.14;
  const design::Design b = design::synthesize(motor(), s);
  Rst dense(a.rst, 100);
  RepetitiveRst fast(law_of(a), 80);
  ASSERT_FALSE(law_of(a).same_signal_filters(law_of(b)));
  std::mt19937 rng(5);
  double worst = max_difference(motor(), dense, fast, rng, 600, 50.0);
  ASSERT_TRUE(dense.set_parameters(b.rst));
  ASSERT_TRUE(fast.set_law(law_of(b)));
  worst = std::max(worst, max_difference(motor(), dense, fast, rng, 600, 50.0));
  EXPECT_LE(worst, 1e-12);
}

TEST(RepetitiveRst, StepAndLawSwapAllocateNothingAndAreNoexcept) {
  static_assert(noexcept(std::declval<RepetitiveRst&>().step(0.0, 0.0)));
  static_assert(noexcept(std::declval<RepetitiveRst&>().set_law(std::declval<const RepetitiveRstLaw&>())));
  static_assert(noexcept(std::declval<RepetitiveRst&>().reset(0.0, 0.0, 0.0)));
  const RepetitiveRstLaw l75 = law_of(design::synthesize(motor(), motor_spec(75)));
  const RepetitiveRstLaw l70 = law_of(design::synthesize(motor(), motor_spec(70)));
  design::DesignSpec s = motor_spec(72);
  s.repetitive->gain = 0.3;
  const RepetitiveRstLaw other = law_of(design::synthesize(motor(), s));
  RepetitiveRst fast(l75, 80);
  double acc = 0.0;
  {
    testing::AllocationCounter counter;
    for (int k = 0; k < 5000; ++k) {
      acc += fast.step(40.0, 35.0 + std::sin(0.1 * k));
      if (k == 1000) fast.set_law(l70);
      if (k == 2000) fast.set_law(other);  // recomputes the stored signals
      if (k == 3000) fast.reset(20.0, 40.0, 40.0);
    }
    fast.step(std::numeric_limits<double>::quiet_NaN(), 1.0);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(std::isfinite(acc));
  EXPECT_EQ(fast.rejected_input_count(), 1u);
}

TEST(RepetitiveRst, RejectsWhatItCannotRun) {
  const RepetitiveRstLaw l75 = law_of(design::synthesize(motor(), motor_spec(75)));
  EXPECT_THROW(RepetitiveRst(l75, 60), std::invalid_argument);  // max_period_samples = 60 < N
  RepetitiveRst fast(l75);
  const RepetitiveRstLaw l80 = law_of(design::synthesize(motor(), motor_spec(80)));
  EXPECT_FALSE(fast.set_law(l80));  // N = 80 beyond the ring sized for 75
  RepetitiveRstLaw bad = l75;
  bad.z2_e.c[0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(fast.set_law(bad));
  bad = l75;
  bad.u_min = bad.u_max;
  EXPECT_FALSE(fast.set_law(bad));
  EXPECT_EQ(fast.period_samples(), 75);
  // Non-finite input: counted, output held, no trace (as control::Rst).
  const design::Design d = design::synthesize(motor(), motor_spec(75));
  Rst dense(d.rst);
  RepetitiveRst f2(law_of(d));
  for (int k = 0; k < 300; ++k) {
    const double y = 30.0 + std::sin(0.2 * k);
    if (k == 100) {
      EXPECT_EQ(f2.step(40.0, std::numeric_limits<double>::quiet_NaN()), f2.output());
      dense.step(40.0, std::numeric_limits<double>::quiet_NaN());
    }
    ASSERT_LE(rel_diff(f2.step(40.0, y), dense.step(40.0, y), 50.0), 1e-12) << "k = " << k;
  }
  EXPECT_EQ(f2.rejected_input_count(), 1u);
}

}  // namespace
}  // namespace fesctl::control
