// The margins from the crossings (closed_loop_margins.cpp) against the grid method they replace
// (closed_loop_grid_margins.cpp, the second method) on many random designs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "fesctl/design/closed_loop.hpp"
#include "fesctl/design/design.hpp"
#include "fesctl/design/design_test_support.hpp"

namespace fesctl::design {
namespace {

// Relative agreement, with +inf equal to +inf and NaN to NaN.
void expect_same(double exact, double grid, double rel, const std::string& what) {
  if (std::isnan(grid) || std::isinf(grid)) {
    EXPECT_EQ(std::isnan(exact), std::isnan(grid)) << what << " exact " << exact << " grid " << grid;
    if (std::isinf(grid)) {
      EXPECT_EQ(exact, grid) << what;
    }
    return;
  }
  EXPECT_NEAR(exact, grid, rel * std::max(std::abs(grid), 1e-300)) << what;
}

void expect_same_margins(const Margins& e, const Margins& g, const std::string& tag) {
  expect_same(e.gain, g.gain, 1e-9, tag + " gain");
  if (std::isfinite(g.gain))
    expect_same(e.w_phase_crossover_rad_s, g.w_phase_crossover_rad_s, 1e-9, tag + " w180");
  expect_same(e.phase_deg, g.phase_deg, 1e-9, tag + " phase");
  if (std::isfinite(g.phase_deg))
    expect_same(e.w_gain_crossover_rad_s, g.w_gain_crossover_rad_s, 1e-9, tag + " wgc");
  expect_same(e.delay_s, g.delay_s, 1e-9, tag + " delay");
  expect_same(e.max_sensitivity, g.max_sensitivity, 1e-9, tag + " max|S|");
  // The grid method's golden-section search places a flat peak to ~sqrt(eps) only.
  expect_same(e.w_max_sensitivity_rad_s, g.w_max_sensitivity_rad_s, 1e-5, tag + " w max|S|");
  EXPECT_EQ(e.open_loop_unstable_poles, g.open_loop_unstable_poles) << tag;
}

bool same(double x, double y, double rel) {
  if (std::isnan(x) || std::isnan(y)) return std::isnan(x) && std::isnan(y);
  if (std::isinf(x) || std::isinf(y)) return x == y;
  return std::abs(x - y) <= rel * std::max(std::abs(y), 1e-300);
}

// A third method for the gain interval: the largest closed-loop pole modulus of
// A R + k q^-nk B S at k just inside and just outside each end.
bool closed_loop_stable(const model::TransferFunction& plant, const RstPolynomials& rst, double k) {
  const poly::Polynomial P = plant.A() * rst.R + plant.delayed_numerator() * rst.S * poly::Polynomial{k};
  for (const poly::Complex& r : P.trimmed(1e-14).roots())
    if (std::abs(r) >= 1.0) return false;
  return true;
}

// Random plants (stable and unstable poles, real and complex, delays 0-4) with pole-placement
// and LQG designs of random speed: the exact margins equal the grid method's.
TEST(ExactMargins, EqualTheGridMethodOnRandomDesigns) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int compared = 0, equal_interval = 0, grid_differs = 0;
  for (int trial = 0; trial < 1500 && compared < 300; ++trial) {
    std::vector<poly::Complex> poles;
    const int na = 1 + trial % 3;
    while (static_cast<int>(poles.size()) < na) {
      const double r = 0.2 + 0.95 * unit(rng);
      if (na - static_cast<int>(poles.size()) >= 2 && unit(rng) < 0.5) {
        const double phi = 0.05 + 1.5 * unit(rng);
        poles.push_back(std::polar(r, phi));
        poles.push_back(std::polar(r, -phi));
      } else {
        poles.emplace_back(unit(rng) < 0.8 ? r : -r, 0.0);
      }
    }
    const poly::Polynomial A = poly::Polynomial::from_roots(poles);
    std::vector<double> b = {0.05 + 0.3 * unit(rng)};
    if (trial % 2 == 1) b.push_back(0.2 * (unit(rng) - 0.3));
    const int nk = trial % 5;
    const model::TransferFunction plant(poly::Polynomial(b), A, nk, 0.05);
    DesignSpec spec;
    spec.method = trial % 3 == 0 ? Method::pole_placement : Method::lqg;
    spec.separation = Separation::incomplete;
    spec.rho = std::pow(10.0, -2.0 + 3.0 * unit(rng));
    spec.observer_rise_time_s = 0.2 + 1.5 * unit(rng);
    spec.reference_rise_time_s = 0.3 + 2.0 * unit(rng);
    if (trial % 4 == 1) spec.Sd = {WeightingFactor::sinusoid(2.0 + 6.0 * unit(rng))};
    RstPolynomials rst;
    try {
      rst = synthesize(plant, spec).feedback_rst;
    } catch (const std::exception&) {
      continue;  // a random spec the design refuses (e.g. not coprime, (2.48) violated)
    }
    const ClosedLoop loop(plant, rst);
    const std::string tag = "trial " + std::to_string(trial);
    const Margins exact = loop.margins(), grid = loop.margins(2000);
    expect_same_margins(exact, grid, tag);
    if (same(exact.gain_lower, grid.gain_lower, 1e-9) && same(exact.gain_upper, grid.gain_upper, 1e-9)) {
      ++equal_interval;
    } else {
      // The grid can step over a crossing: the closed-loop poles decide. Each finite end of
      // the exact interval is a stability boundary, each end of the grid's that differs is not.
      ++grid_differs;
      auto boundary = [&](double end) {
        return closed_loop_stable(plant, rst, end * (1.0 - 1e-6)) !=
               closed_loop_stable(plant, rst, end * (1.0 + 1e-6));
      };
      for (const double end : {exact.gain_lower, exact.gain_upper})
        if (end > 0.0 && std::isfinite(end)) {
          EXPECT_TRUE(boundary(end)) << tag << " exact end " << end;
        }
      if (!same(exact.gain_lower, grid.gain_lower, 1e-9) && grid.gain_lower > 0.0) {
        EXPECT_FALSE(boundary(grid.gain_lower)) << tag << " grid lower " << grid.gain_lower;
      }
      if (!same(exact.gain_upper, grid.gain_upper, 1e-9) && std::isfinite(grid.gain_upper)) {
        EXPECT_FALSE(boundary(grid.gain_upper)) << tag << " grid upper " << grid.gain_upper;
      }
    }
    // The open loop alone (unity feedback around the plant) too.
    expect_same_margins(unity_feedback_margins(plant), unity_feedback_margins(plant, 2000), tag + " unity");
    ++compared;
  }
  EXPECT_GE(compared, 250);
  // (seed 2026: 1 of 300, an upper end at k = 65.57 the grid method misses; closed-loop poles
  // confirm it: max |root| 0.99998 at k = 65, 1.00002 at k = 66)
  EXPECT_LE(grid_differs, compared / 100) << equal_interval << " equal intervals";
}

TEST(ExactMargins, M1LoopAsTheGridMethodAndOctave) {
  // The smallest gain margin of the M1 design: 10.2424485236 at 2.63218657875 rad/s (Octave
  // fzero on imag(L), design_test.cpp); Octave's margin() reports 77 at 15.8 rad/s, another
  // phase crossover of the same loop.
  const Design d = synthesize(testing::m1_plant(), testing::m1_spec());
  const ClosedLoop loop(d.plant, d.feedback_rst);
  const Margins m = loop.margins();
  expect_same_margins(m, loop.margins(2000), "M1");
  EXPECT_NEAR(m.gain, 10.2424485236, 1e-7);
  EXPECT_NEAR(m.w_phase_crossover_rad_s, 2.63218657875, 1e-7);
}

TEST(ExactMargins, AllocateNothing) {
  const Design d = synthesize(testing::m1_plant(), testing::m1_spec());
  const ClosedLoop loop(d.plant, d.feedback_rst);
  Margins m;
  GainInterval g;
  {
    const fesctl::testing::AllocationCounter counter;
    m = loop.margins();
    g = loop.gain_interval();
    EXPECT_EQ(counter.count(), 0U);
  }
  EXPECT_TRUE(g.stable_at_unity);
  EXPECT_GT(m.gain, 1.0);
}

}  // namespace
}  // namespace fesctl::design
