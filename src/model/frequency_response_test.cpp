#include "fesctl/model/frequency_response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fesctl::model {
namespace {

const TransferFunction kM1(Polynomial{0.0035}, Polynomial{1.0, -0.985}, 3, 0.05);

// Golden: scipy.signal.freqz([0,0,0,0.0035],[1,-0.985], worN=w*0.05) magnitudes.
TEST(FrequencyResponse, MagnitudeOfM1) {
  const std::vector<FrequencyPoint> f = frequency_response(kM1, {0.1, 1.0, 10.0, 40.0});
  const double golden[] = {0.22152567, 0.06752044, 0.00712378, 0.00209538};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(f[i].magnitude, golden[i], 1e-8);
    EXPECT_NEAR(f[i].magnitude_db, 20.0 * std::log10(golden[i]), 1e-4);  // golden has 8 digits
  }
}

// Hand: phase(w) = -3 w Ts - atan2(0.985 sin(w Ts), 1 - 0.985 cos(w Ts)) (continuous in w)
// on a dense grid and on a sparse one (the phase needs no unwrapping).
TEST(FrequencyResponse, UnwrappedPhaseFollowsTheDelay) {
  const std::vector<double> w = log_frequency_grid(0.01, std::numbers::pi / 0.05, 400);
  const std::vector<FrequencyPoint> f = frequency_response(kM1, w);
  for (const FrequencyPoint& p : f) {
    const double x = p.omega_rad_s * 0.05;
    const double phase = (-3.0 * x - std::atan2(0.985 * std::sin(x), 1.0 - 0.985 * std::cos(x))) * 180.0 / std::numbers::pi;
    EXPECT_NEAR(p.phase_deg, phase, 1e-9) << p.omega_rad_s;
  }
  EXPECT_LT(f.back().phase_deg, -360.0);
  const std::vector<FrequencyPoint> sparse = frequency_response(kM1, {0.1, 60.0});
  EXPECT_NEAR(sparse[1].phase_deg, (-3.0 * 3.0 - std::atan2(0.985 * std::sin(3.0), 1.0 - 0.985 * std::cos(3.0))) * 180.0 / std::numbers::pi, 1e-9);
}

// Non-minimum phase zero and negative leading coefficient: G = (-1 + 2 q^-1)/(1 - 0.5 q^-1),
// Ts = 1. The phase must agree with the principal value of the response modulo 360 deg
// and change continuously along a dense grid; hand: G(1) = 1/0.5 = 2 > 0, so the phase
// starts at 0 and ends at -180 deg (the response at w = pi is (-3)/(1.5) = -2; the outside
// zero turns the phase by -180 deg more than a minimum-phase zero would).
TEST(FrequencyResponse, NonMinimumPhaseConsistentWithResponse) {
  const TransferFunction g(Polynomial{-1.0, 2.0}, Polynomial{1.0, -0.5}, 0, 1.0);
  const std::vector<FrequencyPoint> f = frequency_response(g, log_frequency_grid(0.001, std::numbers::pi, 300));
  EXPECT_NEAR(f.front().phase_deg, -3.0 * 0.001 * 180.0 / std::numbers::pi, 1e-5);  // hand: slope -3 rad/rad at 0
  EXPECT_NEAR(f.back().phase_deg, -180.0, 1e-9);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double principal = std::arg(f[i].response) * 180.0 / std::numbers::pi;
    const double d = std::remainder(f[i].phase_deg - principal, 360.0);
    EXPECT_NEAR(d, 0.0, 1e-9) << f[i].omega_rad_s;
    if (i > 0) {
      EXPECT_LT(std::abs(f[i].phase_deg - f[i - 1].phase_deg), 5.0);  // continuous
    }
  }
}

// Second method: TransferFunction::frequency_response evaluates each point on its own
// (std::polar, Polynomial::evaluate, library complex division); the grid version turns the
// phasor from point to point and must agree to 1e-12 relative on a 1000-point log grid (the
// compare benchmark's), a coarse grid (every step direct), and a lightly damped degree-4
// plant with a non-minimum-phase zero (response near the resonance amplifies rounding).
TEST(FrequencyResponse, GridAgreesWithPointwiseEvaluation) {
  const TransferFunction resonant(
      Polynomial{0.2, -0.5, 0.1},
      Polynomial::from_roots({{0.95, 0.25}, {0.95, -0.25}, {0.6, 0.0}, {-0.3, 0.0}}), 2, 0.01);
  struct Case {
    const TransferFunction* g;
    std::vector<double> w;
  };
  const std::vector<Case> cases = {
      {&kM1, log_frequency_grid(1e-2, std::numbers::pi / 0.05, 1000)},
      {&kM1, log_frequency_grid(1e-2, std::numbers::pi / 0.05, 12)},
      {&resonant, log_frequency_grid(1e-3, std::numbers::pi / 0.01, 1000)},
  };
  for (const Case& c : cases) {
    const std::vector<FrequencyPoint> f = frequency_response(*c.g, c.w);
    const std::vector<Complex> h = frequency_response_values(*c.g, c.w);
    ASSERT_EQ(f.size(), c.w.size());
    ASSERT_EQ(h.size(), c.w.size());
    for (std::size_t i = 0; i < c.w.size(); ++i) {
      const Complex direct = c.g->frequency_response(c.w[i]);
      EXPECT_LE(std::abs(f[i].response - direct), 1e-12 * std::abs(direct)) << c.w[i];
      EXPECT_LE(std::abs(h[i] - direct), 1e-12 * std::abs(direct)) << c.w[i];
      EXPECT_NEAR(f[i].magnitude, std::abs(direct), 1e-12 * std::abs(direct));
      const double principal = std::arg(direct) * 180.0 / std::numbers::pi;
      EXPECT_NEAR(std::remainder(f[i].phase_deg - principal, 360.0), 0.0, 1e-9) << c.w[i];
    }
  }
  EXPECT_THROW(frequency_response_values(kM1, {1.0, 0.5}), std::invalid_argument);
}

TEST(FrequencyResponse, RejectsBadGrid) {
  EXPECT_THROW(frequency_response(kM1, {1.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(frequency_response(kM1, {-1.0}), std::invalid_argument);
  EXPECT_THROW(frequency_response(kM1, {100.0}), std::invalid_argument);  // above pi/Ts = 62.8
  EXPECT_THROW(log_frequency_grid(0.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(log_frequency_grid(0.1, 1.0, 1), std::invalid_argument);
  const std::vector<double> g = log_frequency_grid(0.1, 10.0, 3);
  EXPECT_NEAR(g[1], 1.0, 1e-15);
}

}  // namespace
}  // namespace fesctl::model
