#include "fesctl/design/closed_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "fesctl/model/step_info.hpp"

namespace fesctl::design {
namespace {

// The second method: the stable set of plant-gain factors k from the roots of the
// characteristic polynomial A R + k q^-nk B S on a logarithmic scan of k, each boundary
// refined by bisection on "all roots inside the unit circle". Returns the interval that
// holds k = 1 (NaN, NaN when the loop is unstable there).
std::pair<double, double> scanned_gain_interval(const model::TransferFunction& plant,
                                                const RstPolynomials& rst) {
  const poly::Polynomial AR = plant.A() * rst.R;
  const poly::Polynomial BS = plant.delayed_numerator() * rst.S;
  auto stable = [&](double k) {
    const poly::Polynomial P = AR + BS * poly::Polynomial{k};
    for (const poly::Complex& r : P.trimmed(1e-14).roots())
      if (std::abs(r) >= 1.0) return false;
    return true;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!stable(1.0)) return {nan, nan};
  auto edge = [&](double inside, double outside) {
    for (int it = 0; it < 80; ++it) {
      const double mid = std::sqrt(inside * outside);
      (stable(mid) ? inside : outside) = mid;
    }
    return std::sqrt(inside * outside);
  };
  double lower = 0.0, upper = std::numeric_limits<double>::infinity();
  for (double k = 1.0; k > 1e-6; k /= 1.01) {
    if (!stable(k / 1.01)) {
      lower = edge(k, k / 1.01);
      break;
    }
  }
  for (double k = 1.0; k < 1e6; k *= 1.01) {
    if (!stable(k * 1.01)) {
      upper = edge(k, k * 1.01);
      break;
    }
  }
  return {lower, upper};
}

RstPolynomials unity_rst(double Ts_s) {
  RstPolynomials rst;
  rst.R = poly::Polynomial{1.0};
  rst.S = poly::Polynomial{1.0};
  rst.T = poly::Polynomial{1.0};
  rst.Ts_s = Ts_s;
  return rst;
}

TEST(GainInterval, UnstablePlantWithDelayByHand) {
  // L = k q^-1 / (1 - 1.5 q^-1): P = 1 + (k - 1.5) q^-1, pole 1.5 - k: stable for 0.5 < k < 2.5.
  const model::TransferFunction plant(poly::Polynomial{1.0}, poly::Polynomial{1.0, -1.5}, 1, 0.1);
  const GainInterval g = ClosedLoop(plant, unity_rst(0.1)).gain_interval();
  EXPECT_TRUE(g.stable_at_unity);
  EXPECT_EQ(g.open_loop_unstable_poles, 1);
  EXPECT_NEAR(g.lower, 0.5, 1e-9);
  EXPECT_NEAR(g.upper, 2.5, 1e-9);
}

TEST(GainInterval, UnstablePlantWithoutDelayHasNoUpperLimit) {
  // L = k / (1 - 1.5 q^-1): pole 1.5 / (1 + k), stable for every k > 0.5 (by hand).
  const model::TransferFunction plant(poly::Polynomial{1.0}, poly::Polynomial{1.0, -1.5}, 0, 0.1);
  const GainInterval g = ClosedLoop(plant, unity_rst(0.1)).gain_interval();
  EXPECT_NEAR(g.lower, 0.5, 1e-9);
  EXPECT_TRUE(std::isinf(g.upper));
}

TEST(GainInterval, AgreesWithAScanOfTheClosedLoopPoles) {
  // Open-loop stable and unstable plants, with delays, complex poles and an integrating
  // controller (a pole of L on the unit circle); the Nyquist count against the root scan.
  struct Case {
    poly::Polynomial B, A;
    int nk;
    poly::Polynomial R, S;
  };
  const std::vector<Case> cases = {
      {poly::Polynomial{0.2}, poly::Polynomial{1.0, -0.9}, 3, poly::Polynomial{1.0}, poly::Polynomial{1.0}},
      {poly::Polynomial{1.0}, poly::Polynomial{1.0, -1.5}, 1, poly::Polynomial{1.0}, poly::Polynomial{1.0}},
      {poly::Polynomial{0.3, 0.1}, poly::Polynomial{1.0, -2.2, 1.17}, 1, poly::Polynomial{1.0},
       poly::Polynomial{2.0, -1.2}},
      {poly::Polynomial{0.1}, poly::Polynomial{1.0, -1.2}, 2, poly::Polynomial{1.0, -1.0},
       poly::Polynomial{3.0, -2.5}},
      {poly::Polynomial{0.05, 0.04}, poly::Polynomial{1.0, -1.6, 0.8}, 2, poly::Polynomial{1.0, -1.0},
       poly::Polynomial{1.5, -1.2}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const model::TransferFunction plant(c.B, c.A, c.nk, 0.05);
    RstPolynomials rst = unity_rst(0.05);
    rst.R = c.R;
    rst.S = c.S;
    const GainInterval g = ClosedLoop(plant, rst).gain_interval();
    const auto [lower, upper] = scanned_gain_interval(plant, rst);
    SCOPED_TRACE("case " + std::to_string(i));
    EXPECT_EQ(g.stable_at_unity, !std::isnan(lower));
    if (std::isnan(lower)) continue;
    EXPECT_NEAR(g.lower, lower, 1e-6 * std::max(1.0, lower));
    if (std::isinf(upper)) {
      EXPECT_TRUE(std::isinf(g.upper));
    } else {
      EXPECT_NEAR(g.upper, upper, 1e-6 * upper);
    }
  }
}

TEST(ClosedLoop, ReferenceStepOfAFirstOrderLoopByHand) {
  // Plant 0.1 q^-1 (A = 1), R = 1 - q^-1, S = T = 1: P = 1 - 0.9 q^-1,
  // T_r = 0.1 q^-1/(1 - 0.9 q^-1), y(k) = 1 - 0.9^k.
  // hand: 10 % at k = 1, 90 % at k = ln 0.1/ln 0.9 = 21.85 (interpolated 21.86), Ts = 0.1.
  const model::TransferFunction plant(poly::Polynomial{0.1}, poly::Polynomial{1.0}, 1, 0.1);
  RstPolynomials rst;
  rst.R = poly::Polynomial{1.0, -1.0};
  rst.S = poly::Polynomial{1.0};
  rst.T = poly::Polynomial{1.0};
  const StepMetrics m = ClosedLoop(plant, rst).reference_step();
  EXPECT_NEAR(m.final_value, 1.0, 1e-12);
  EXPECT_NEAR(m.overshoot_pct, 0.0, 1e-12);
  EXPECT_NEAR(m.rise_time_s, (21.854 - 1.0) * 0.1, 0.01);
}

TEST(ClosedLoop, ReferenceStepEqualsStepInfoOfTheReferenceLoop) {
  // reference_step finds the poles once and repeats model::step_horizon's formula: the same
  // metrics as model::step_info on T_r = q^-nk B T / P (second method: the recursion of
  // TransferFunction::simulate), to rounding. Its own recursion subtracts a_1 y(k-1) last (a
  // short dependency chain), so the samples differ in the last bits: here the metrics agree
  // to about 1e-14 relative (tested to 1e-12). A settling instant where the response crosses
  // its band slowly amplifies that: 4e-9 relative on the slow M1 loop.
  const std::vector<std::pair<model::TransferFunction, RstPolynomials>> loops = [] {
    std::vector<std::pair<model::TransferFunction, RstPolynomials>> v;
    const model::TransferFunction p1(poly::Polynomial{0.1}, poly::Polynomial{1.0}, 1, 0.1);
    RstPolynomials r1;
    r1.R = poly::Polynomial{1.0, -1.0};
    r1.S = poly::Polynomial{1.0};
    r1.T = poly::Polynomial{1.0};
    v.emplace_back(p1, r1);
    // P = (1 - 0.5 q^-1)(1 - q^-1) + 0.15 q^-1 = 1 - 1.35 q^-1 + 0.5 q^-2: poles of modulus
    // sqrt(0.5) (hand), an overshoot.
    const model::TransferFunction p2(poly::Polynomial{0.1}, poly::Polynomial{1.0, -0.5}, 1, 0.05);
    RstPolynomials r2;
    r2.R = poly::Polynomial{1.0, -1.0};
    r2.S = poly::Polynomial{1.5};
    r2.T = poly::Polynomial{1.5};
    v.emplace_back(p2, r2);
    return v;
  }();
  for (const auto& [plant, rst] : loops) {
    const StepMetrics m = ClosedLoop(plant, rst).reference_step();
    const model::TransferFunction tr(plant.delayed_numerator() * rst.T,
                                     plant.A() * rst.R + plant.delayed_numerator() * rst.S, 0, plant.Ts_s());
    const model::StepInfo info = model::step_info(tr, {}, 200000);
    EXPECT_EQ(m.final_value, info.y_final);  // the dc gain, no recursion
    EXPECT_NEAR(m.rise_time_s, info.rise_time_s, 1e-12 * info.rise_time_s);
    EXPECT_NEAR(m.overshoot_pct, info.overshoot_pct, 1e-12 * std::max(info.overshoot_pct, 1.0));
    EXPECT_NEAR(m.settling_time_s, info.settling_time_s, 1e-12 * info.settling_time_s);
    // With the poles passed in (as analyze() does): the same numbers as reference_step().
    const ClosedLoop loop(plant, rst);
    const StepMetrics mp = loop.reference_step(loop.poles());
    EXPECT_EQ(mp.final_value, m.final_value);
    EXPECT_EQ(mp.rise_time_s, m.rise_time_s);
    EXPECT_EQ(mp.overshoot_pct, m.overshoot_pct);
    EXPECT_EQ(mp.settling_time_s, m.settling_time_s);
  }
}

TEST(ClosedLoop, ProportionalLoopByHand) {
  // Plant 0.5 q^-1/(1 - 0.5 q^-1), controller R = 1, S = T = 1: P = 1 - 0.5 q^-1 + 0.5 q^-1 = 1
  // (dead beat), S = A/1, T = 0.5 q^-1, L = 0.5 q^-1/(1 - 0.5 q^-1).
  const model::TransferFunction plant(poly::Polynomial{0.5}, poly::Polynomial{1.0, -0.5}, 1, 1.0);
  RstPolynomials rst;
  rst.R = poly::Polynomial{1.0};
  rst.S = poly::Polynomial{1.0};
  rst.T = poly::Polynomial{1.0};
  const ClosedLoop loop(plant, rst);
  EXPECT_TRUE(poly::approx_equal(loop.characteristic(), poly::Polynomial{1.0, 0.0}, 1e-15));
  EXPECT_TRUE(loop.stable());
  const FrequencyPoint f = loop.at(std::numbers::pi);
  // hand at w = pi (q^-1 = -1): S = 1.5, T = -0.5, L = -0.5/1.5
  EXPECT_NEAR(f.S.real(), 1.5, 1e-12);
  EXPECT_NEAR(f.T.real(), -0.5, 1e-12);
  EXPECT_NEAR((f.S + f.T).real(), 1.0, 1e-12);  // (2.13)
  const Margins m = loop.margins();
  // |L| = 0.5/|1 - 0.5 e^-jw| <= 1 everywhere: no gain crossover; phase crossover at pi with
  // |L| = 1/3 -> gm = 3; max |S| = 1.5 at pi.
  EXPECT_NEAR(m.gain, 3.0, 1e-9);
  EXPECT_TRUE(std::isinf(m.phase_deg));
  EXPECT_NEAR(m.max_sensitivity, 1.5, 1e-9);
}

TEST(ClosedLoop, IntegratorLoopMarginsByHand) {
  // L = k q^-1/(1 - q^-1) with k = 0.5: |L| = 1 where |e^{jw} - 1| = 0.5 -> w = 2 asin(0.25);
  // arg L = -pi/2 - w/2 + ... hand: L(e^jw) = k/(e^{jw} - 1), arg = -(pi/2 + w/2),
  // pm = pi/2 - w/2; phase crossover at w = pi with |L| = k/2 -> gm = 4.
  const model::TransferFunction plant(poly::Polynomial{0.5}, poly::Polynomial{1.0, -1.0}, 1, 1.0);
  RstPolynomials rst;
  rst.S = poly::Polynomial{1.0};
  rst.T = poly::Polynomial{1.0};
  const Margins m = ClosedLoop(plant, rst).margins();
  const double wgc = 2.0 * std::asin(0.25);
  EXPECT_NEAR(m.w_gain_crossover_rad_s, wgc, 1e-9);
  EXPECT_NEAR(m.phase_deg, (std::numbers::pi / 2 - wgc / 2) * 180 / std::numbers::pi, 1e-7);
  EXPECT_NEAR(m.delay_s, (std::numbers::pi / 2 - wgc / 2) / wgc, 1e-7);
  EXPECT_NEAR(m.gain, 4.0, 1e-9);
}

// Golden values for unity_feedback_margins: margins_golden_scipy.py beside this file (scipy
// 1.10), a second method — L(e^jwTs) on a uniform grid of 2,000,001 frequencies in (0, pi/Ts]
// (not the log grid of margins()), crossings refined by brentq, the peak of |S| by
// minimize_scalar.
TEST(UnityFeedbackMargins, FirstOrderLoopWithDelayMatchesScipy) {
  // L = 0.2 q^-3/(1 - 0.9 q^-1), Ts = 0.05 s (dc gain 2: both crossovers exist).
  const model::TransferFunction L(poly::Polynomial{0.2}, poly::Polynomial{1.0, -0.9}, 3, 0.05);
  const Margins m = unity_feedback_margins(L);
  EXPECT_NEAR(m.gain, 3.23292805, 1e-6);
  EXPECT_NEAR(m.w_phase_crossover_rad_s, 13.73556397, 1e-6);
  EXPECT_NEAR(m.phase_deg, 93.67369067, 1e-6);
  EXPECT_NEAR(m.w_gain_crossover_rad_s, 3.656574335, 1e-6);
  EXPECT_NEAR(m.delay_s, 0.4471163923, 1e-7);
  EXPECT_NEAR(m.max_sensitivity, 1.51290168, 1e-7);
  EXPECT_NEAR(m.w_max_sensitivity_rad_s, 11.26742947, 1e-4);  // flat peak: w is less sharp than |S|
}

TEST(UnityFeedbackMargins, ModelM1HasNoGainCrossover) {
  // M1 (at 2002 Tabelle 2): 0.0035 q^-3/(1 - 0.985 q^-1), |L| <= 0.233 < 1 everywhere, so the
  // phase and delay margins do not exist (+inf). Golden values: scipy as above.
  const model::TransferFunction L(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
  const Margins m = unity_feedback_margins(L);
  EXPECT_NEAR(m.gain, 177.7714491, 1e-5);
  EXPECT_NEAR(m.w_phase_crossover_rad_s, 12.74953636, 1e-6);
  EXPECT_TRUE(std::isinf(m.phase_deg));
  EXPECT_TRUE(std::isinf(m.delay_s));
  EXPECT_NEAR(m.max_sensitivity, 1.007610972, 1e-8);
  EXPECT_NEAR(m.w_max_sensitivity_rad_s, 5.82863821, 1e-3);
}

TEST(UnityFeedbackMargins, AgreesWithTheRstLoopItStandsFor) {
  // Property: unity feedback is the RST loop R = S = T = 1 (ProportionalLoopByHand's loop,
  // whose L(pi) = -1/3 gives the gain margin 3 at the Nyquist frequency by hand, max|S| = 1.5).
  const model::TransferFunction plant(poly::Polynomial{0.5}, poly::Polynomial{1.0, -0.5}, 1, 1.0);
  const Margins m = unity_feedback_margins(plant);
  EXPECT_NEAR(m.gain, 3.0, 1e-9);
  EXPECT_NEAR(m.w_phase_crossover_rad_s, std::numbers::pi, 1e-9);
  EXPECT_TRUE(std::isinf(m.phase_deg));
  EXPECT_NEAR(m.max_sensitivity, 1.5, 1e-9);
}

}  // namespace
}  // namespace fesctl::design
