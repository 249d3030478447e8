// Thesis Tables 2.3-2.5 (and Schauer et al., at 2002 Tabelle 1): the influence of each tuning parameter
// on command response, disturbance rejection and noise sensitivity, measured on the published
// plants.
//   command response     : 10-90 % rise time of the reference step
//   disturbance rejection: integral of |y| after a unit step output disturbance (S step)
//   noise sensitivity    : sum of squares of the impulse response of T (variance gain from
//                          white measurement noise to the noise-free output x)
#include <gtest/gtest.h>

#include <cmath>

#include "fesctl/design/design.hpp"
#include "fesctl/design/design_test_support.hpp"

namespace fesctl::design {
namespace {

using namespace fesctl::design::testing;

struct Behaviour {
  double rise_s;
  double disturbance_iae;
  double noise_gain;
};

Behaviour behaviour(const Design& d) {
  const ClosedLoop loop(d.plant, d.rst);
  const int n = 4000;
  std::vector<double> step(n, 1.0), impulse(n, 0.0);
  impulse[0] = 1.0;
  const std::vector<double> ys = loop.output_response_to_disturbance(step);
  double iae = 0.0;
  for (double v : ys) iae += std::abs(v);
  const model::TransferFunction T(d.plant.delayed_numerator() * d.rst.S, loop.characteristic(), 0, d.plant.Ts_s());
  double h2 = 0.0;
  for (double v : T.impulse_response(n)) h2 += v * v;
  return {d.analysis->reference_step.rise_time_s, iae * d.plant.Ts_s(), h2};
}

Behaviour with(const model::TransferFunction& plant, DesignSpec s) { return behaviour(design_controller(plant, s)); }

// Unchanged quantities agree to the accuracy of simulating loops with poles near z = 1 in
// which the reference-model factor A_t appears in both R and S.
constexpr double kSame = 1e-5;

TEST(TuningInfluence, Table23Lqg) {
  const DesignSpec base = m1_spec();
  const Behaviour b = with(m1_plant(), base);
  DesignSpec s = base;
  s.rho = 0.01;  // rho down: command -, disturbance better, noise worse
  Behaviour x = with(m1_plant(), s);
  EXPECT_NEAR(x.rise_s, b.rise_s, kSame);
  EXPECT_LT(x.disturbance_iae, b.disturbance_iae);
  EXPECT_GT(x.noise_gain, b.noise_gain);
  s = base;
  s.rho = 1.0;  // rho up: the opposite
  x = with(m1_plant(), s);
  EXPECT_GT(x.disturbance_iae, b.disturbance_iae);
  EXPECT_LT(x.noise_gain, b.noise_gain);
  s = base;
  s.observer_rise_time_s = 0.5;  // t_r^C down: disturbance better, noise worse
  x = with(m1_plant(), s);
  EXPECT_NEAR(x.rise_s, b.rise_s, kSame);
  EXPECT_LT(x.disturbance_iae, b.disturbance_iae);
  EXPECT_GT(x.noise_gain, b.noise_gain);
  s = base;
  s.reference_rise_time_s = 1.0;  // t_r^{A_r} down: faster, S and T unchanged
  x = with(m1_plant(), s);
  EXPECT_LT(x.rise_s, b.rise_s);
  EXPECT_NEAR(x.disturbance_iae, b.disturbance_iae, kSame * b.disturbance_iae);
  EXPECT_NEAR(x.noise_gain, b.noise_gain, kSame * b.noise_gain);
}

TEST(TuningInfluence, Table24PolePlacementIncompleteSeparation) {
  const DesignSpec base = motor_spec();
  const Behaviour b = with(motor_plant(), base);
  DesignSpec s = base;
  s.observer_rise_time_s = 0.05;  // t_r^{A_o} down: command -, disturbance better, noise worse
  Behaviour x = with(motor_plant(), s);
  EXPECT_NEAR(x.rise_s, b.rise_s, kSame);
  EXPECT_LT(x.disturbance_iae, b.disturbance_iae);
  EXPECT_GT(x.noise_gain, b.noise_gain);
  s = base;
  s.reference_rise_time_s = 0.06;  // t_r^{A_r} down: faster AND disturbance better, noise worse
  x = with(motor_plant(), s);
  EXPECT_LT(x.rise_s, b.rise_s);
  EXPECT_LT(x.disturbance_iae, b.disturbance_iae);
  EXPECT_GT(x.noise_gain, b.noise_gain);
  s = base;
  s.reference_rise_time_s = 0.2;  // t_r^{A_r} up: slower, worse, better
  x = with(motor_plant(), s);
  EXPECT_GT(x.rise_s, b.rise_s);
  EXPECT_GT(x.disturbance_iae, b.disturbance_iae);
  EXPECT_LT(x.noise_gain, b.noise_gain);
}

TEST(TuningInfluence, Table25PolePlacementCompleteSeparation) {
  DesignSpec base = motor_spec();
  base.separation = Separation::complete;
  base.closed_loop_rise_time_s = 0.08;
  const Behaviour b = with(motor_plant(), base);
  DesignSpec s = base;
  s.closed_loop_rise_time_s = 0.05;  // t_r^{Ā_cl} down: disturbance better, noise worse
  Behaviour x = with(motor_plant(), s);
  EXPECT_NEAR(x.rise_s, b.rise_s, kSame);
  EXPECT_LT(x.disturbance_iae, b.disturbance_iae);
  EXPECT_GT(x.noise_gain, b.noise_gain);
  s = base;
  s.reference_rise_time_s = 0.05;  // t_r^{A_r} down: only faster
  x = with(motor_plant(), s);
  EXPECT_LT(x.rise_s, b.rise_s);
  EXPECT_NEAR(x.disturbance_iae, b.disturbance_iae, kSame * b.disturbance_iae);
  EXPECT_NEAR(x.noise_gain, b.noise_gain, kSame * b.noise_gain);
}

}  // namespace
}  // namespace fesctl::design
