#include "fesctl/sessions/isotonic_identification.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fesctl/ident/prbs.hpp"
#include "fesctl/sessions/isotonic_design.hpp"

namespace fesctl::sessions {
namespace {

/// A Test PRBS record made from seed 000 model M1 (0.0035 q^-3 / (1 - 0.985 q^-1)) around
/// 250 us / 50 rpm, with the intra-cycle ripple (2 rpm at the crank frequency), a fatigue
/// drift of -1.2 rpm/min and white measurement noise.
TestRecord m1_prbs_record(double duration_s) {
  const double Ts = 0.05;
  ident::PrbsOptions po;
  po.samples = static_cast<int>(duration_s / Ts) + 1;
  po.hold_samples = 10;
  po.mean = 250.0;
  po.amplitude = 100.0;
  po.period_samples = 127 * 10;
  const std::vector<double> u = ident::prbs(po);
  std::mt19937 gen(5);
  std::normal_distribution<double> noise(0.0, 0.3);
  TestRecord r;
  r.name = "prbs";
  r.loop.stop_reason = runtime::StopReason::end_of_test;
  double x = 0.0, theta = 0.0;
  std::vector<double> w_hist(4, 0.0);
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double t = static_cast<double>(k) * Ts;
    // x(k) = 0.985 x(k-1) + 0.0035 w(k-3), deviation variables
    x = 0.985 * x + 0.0035 * w_hist[2];
    w_hist = {u[k] - 250.0, w_hist[0], w_hist[1], w_hist[2]};
    const double v = 50.0 + x - 0.02 * t;
    r.t_s.push_back(t);
    r.angle_rad.push_back(std::fmod(theta, 2 * M_PI));
    r.cadence_rpm.push_back(v + 2.0 * std::cos(theta) + noise(gen));
    r.pulse_width_us.push_back(u[k]);
    r.reference_rpm.push_back(0.0);
    r.resistance.push_back(1.0);
    theta += v * 2 * M_PI / 60.0 * Ts;
  }
  return r;
}

TEST(IsotonicIdentification, RecoversSeedModelM1FromAPrbsTest) {
  IsotonicConfig cfg;
  cfg.subject = "S1";
  const IdentificationResult id = identify_cadence_model(m1_prbs_record(240.0), cfg);
  EXPECT_EQ(id.nk, 3);  // seed 000 §4.1: nk = 3 by correlation
  ASSERT_EQ(id.candidates.size(), 3u);
  EXPECT_EQ(id.candidates[id.chosen].den_degree, 1);  // the simplest model is kept
  // seed 000 Table 2: DC gain 0.0035/0.015 = 0.233 rpm/us; tau = -0.05/ln 0.985 = 3.31 s;
  // 10-90 % rise time tau ln 9 = 7.27 s (Table 2 prints 7.29 s)
  EXPECT_NEAR(id.dc_gain_rpm_per_us, 0.2333, 0.2333 * 0.04);
  EXPECT_NEAR(id.time_constant_s, 3.308, 3.308 * 0.06);
  EXPECT_NEAR(id.rise_time_s, 7.27, 7.27 * 0.06);
  for (const CandidateModel& c : id.candidates) {
    EXPECT_GT(c.fit_validation_percent, 50.0) << c.den_degree;
    EXPECT_EQ(c.response.size(), id.t_s.size());
  }
}

TEST(IsotonicIdentification, RefusesAStoppedTest) {
  IsotonicConfig cfg;
  cfg.subject = "S1";
  TestRecord r = m1_prbs_record(60.0);
  r.loop.stop_reason = runtime::StopReason::stale_sensor;
  EXPECT_THROW(identify_cadence_model(r, cfg), std::runtime_error);
}

TEST(IsotonicDesign, SdKeepsTheCadenceRippleOutOfThePulseWidth) {
  // seed 000 Table 2: M1 with rho = 0.1, t_obs = 1 s, t_rF = 2 s, S_d at 50 rpm
  IsotonicConfig cfg;
  cfg.subject = "S1";
  const model::TransferFunction m1(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
  const CadenceController with = design_cadence_controller(m1, cfg, true);
  const CadenceController without = design_cadence_controller(m1, cfg, false);
  EXPECT_NEAR(with.omega_d_rad_s, 5.236, 1e-3);  // 2 pi 50/60
  ASSERT_TRUE(with.accepted) << with.refusal;
  // seed 000 §4.2 / Bild 12: |W(5.24)| = 0 and |S(5.24)| = 1
  EXPECT_LT(with.W_at_omega_d, 1e-6);
  EXPECT_NEAR(with.S_at_omega_d, 1.0, 1e-6);
  EXPECT_GT(without.W_at_omega_d, 1.0);  // us of pulse width per rpm of ripple
  // the reference model: critically damped with omega_0 = 3.2 / t_rF (2.56): 10-90 % rise
  // time 3.36 / omega_0 = 2.1 s
  EXPECT_NEAR(with.reference_rise_time_s, 2.1, 0.15);
  EXPECT_GE(with.margins.gain, 2.0);
  EXPECT_GE(with.margins.phase_deg, 30.0);
  EXPECT_EQ(with.bode.w_rad_s.size(), with.bode.S_dB.size());
  // a demand the loop cannot meet is refused, naming the margin
  cfg.design.min_phase_margin_deg = 89.0;
  const CadenceController strict = design_cadence_controller(m1, cfg, true);
  EXPECT_FALSE(strict.accepted);
  EXPECT_NE(strict.refusal.find("phase margin"), std::string::npos) << strict.refusal;
}

}  // namespace
}  // namespace fesctl::sessions
