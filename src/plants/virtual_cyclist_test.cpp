#include "fesctl/plants/virtual_cyclist.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <random>

#include "allocation_counter.hpp"
#include "fesctl/plants/test_support.hpp"
#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::plants {
namespace {

using test::mean;
using test::run_open_loop;

std::function<double(int)> constant(double w) {
  return [w](int) { return w; };
}

double steady_cadence(const VirtualSubject& s, double w, double resistance, std::uint64_t seed = 5) {
  const test::Trace tr = run_open_loop(s, 800, constant(w), seed, 50.0,
                                       [resistance](int k, VirtualCyclist& c) {
                                         if (k == 0) c.set_resistance(resistance);
                                       });
  return mean(tr.true_cadence_rpm, 400, 800);  // last 20 s of 40 s
}

TEST(VirtualCyclist, SteadyCadenceRisesWithPulseWidthAndFallsWithResistance) {
  for (const char* name : {"S1", "S2"}) {
    const VirtualSubject s = subject_preset(name);
    const double r0 = s.cyclist.nominal_resistance_Nms;
    const double c250 = steady_cadence(s, 250, r0);
    const double c300 = steady_cadence(s, 300, r0);
    const double c350 = steady_cadence(s, 350, r0);
    EXPECT_LT(c250 + 3.0, c300) << name;
    EXPECT_LT(c300 + 3.0, c350) << name;
    // The PRBS operating point of seed 000 §4.1: about 50 rpm at the nominal pulse width.
    EXPECT_NEAR(c300, 50.0, 6.0) << name;
    const double heavier = steady_cadence(s, 300, 1.5 * r0);
    const double lighter = steady_cadence(s, 300, 0.5 * r0);
    EXPECT_LT(heavier + 3.0, c300) << name;
    EXPECT_GT(lighter, c300 + 3.0) << name;
  }
}

TEST(VirtualCyclist, CadenceSpectrumPeaksAtOnceAndTwiceTheCadence) {
  // Thesis §4.6.2 / Fig. 4.18: asymmetry gives the cadence frequency, the legs' weight
  // twice the cadence. 60 s of steady cycling at constant pulse width (S1).
  const VirtualSubject s = subject_preset("S1");
  const test::Trace tr = run_open_loop(s, 1600, constant(300), 9);
  std::vector<double> y(tr.cadence_rpm.begin() + 400, tr.cadence_rpm.end());
  std::vector<double> u(y.size(), 0.0);
  test::detrend(u, y);
  const double f0_Hz = mean(tr.true_cadence_rpm, 400, 1600) / 60.0;
  const double Ts = 0.05;
  const int n = static_cast<int>(y.size());
  std::vector<std::pair<double, double>> spectrum;  // (f, power)
  for (double f = 0.2; f < 3.0 * f0_Hz; f += 0.005) {
    std::complex<double> acc = 0.0;
    for (int k = 0; k < n; ++k) acc += y[k] * std::polar(1.0, -2.0 * std::numbers::pi * f * k * Ts);
    spectrum.emplace_back(f, std::norm(acc) / n);
  }
  auto peak_near = [&](double f) {
    double best = 0.0;
    for (const auto& [fi, p] : spectrum) {
      if (std::abs(fi - f) < 0.04 * f) best = std::max(best, p);
    }
    return best;
  };
  std::vector<double> powers;
  for (const auto& sp : spectrum) powers.push_back(sp.second);
  std::nth_element(powers.begin(), powers.begin() + powers.size() / 2, powers.end());
  const double median = powers[powers.size() / 2];
  EXPECT_GT(peak_near(f0_Hz), 20.0 * median);
  EXPECT_GT(peak_near(2.0 * f0_Hz), 20.0 * median);
  // And these are the largest components: nothing away from f0, 2 f0 is as strong.
  double elsewhere = 0.0;
  for (const auto& [f, p] : spectrum) {
    if (std::abs(f - f0_Hz) > 0.1 * f0_Hz && std::abs(f - 2.0 * f0_Hz) > 0.1 * f0_Hz && f > 0.3) {
      elsewhere = std::max(elsewhere, p);
    }
  }
  EXPECT_GT(std::min(peak_near(f0_Hz), peak_near(2.0 * f0_Hz)), elsewhere);
  // The ripple is a few rpm (seed 000 Bild 9, thesis Fig. 4.16-4.17).
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  EXPECT_GT(*hi - *lo, 3.0);
  EXPECT_LT(*hi - *lo, 25.0);
}

TEST(VirtualCyclist, FatigueLowersCadenceAtConstantStimulation) {
  // Seed 000 Bild 9 / thesis Fig. 6.2: slow steady decline. 10 minutes at 300 us (S1).
  const VirtualSubject s = subject_preset("S1");
  VirtualCyclist probe(s.cyclist, 1);
  const test::Trace tr = run_open_loop(s, 12000, constant(300), 3);
  const double first_minute = mean(tr.true_cadence_rpm, 400, 1600);
  const double last_minute = mean(tr.true_cadence_rpm, 10800, 12000);
  EXPECT_GT(first_minute - last_minute, 2.0);
  EXPECT_GT(last_minute, 15.0);  // slowed, not stopped
  // Without fatigue (very long time constant) there is no such decline.
  VirtualSubject fresh = s;
  for (MuscleParameters& m : fresh.cyclist.muscles) m.fatigue_time_constant_s = 1e9;
  const test::Trace tf = run_open_loop(fresh, 12000, constant(300), 3);
  EXPECT_LT(std::abs(mean(tf.true_cadence_rpm, 400, 1600) - mean(tf.true_cadence_rpm, 10800, 12000)), 1.0);
}

TEST(VirtualCyclist, PropertyNoPulseAboveItsLimitIsEverApplied) {
  VirtualSubject s = subject_preset("S2");
  for (stim::ChannelSettings& c : s.pattern.channels) c.limits.max_pulse_width_us = 400.0;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> command(-500.0, 5000.0);
  // Random commands, NaN and infinity included; the cyclist records what it received.
  VirtualCyclist cyclist(s.cyclist, 2);
  stim::StimulationPattern pattern(s.pattern);
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses{};
  cyclist.start(0.0, 40.0);
  for (int k = 0; k < 4000; ++k) {
    double w = command(rng);
    if (k % 50 == 7) w = std::numeric_limits<double>::quiet_NaN();
    if (k % 50 == 9) w = std::numeric_limits<double>::infinity();
    pattern.decide(cyclist.crank_angle_rad(), cyclist.cadence_rpm(), w, pulses);
    cyclist.advance(0.05, pulses);
  }
  for (const stim::ChannelSettings& c : s.pattern.channels) {
    EXPECT_GT(cyclist.max_received_pulse_width_us(c.channel), 0.0) << c.name;
    EXPECT_LE(cyclist.max_received_pulse_width_us(c.channel), 400.0) << c.name;
    EXPECT_LE(cyclist.max_received_current_mA(c.channel), c.limits.max_current_mA) << c.name;
  }
}

TEST(VirtualCyclist, ActivationFollowsDelayAndFirstOrderRise) {
  // One muscle, pulses every 50 ms from t = 0 at saturation: activation 0 until the
  // contraction delay t1, then 1 - exp(-(t - t1)/t_act) (Fig. 4.14; hand-computed).
  CyclistParameters p = cyclist_preset("S1");
  p.muscles.resize(1);
  p.torque_noise_Nm = 0.0;
  MuscleParameters& m = p.muscles[0];
  m.contraction_delay_s = 0.06;
  m.activation_time_constant_s = 0.08;
  m.fatigue_time_constant_s = 1e9;
  VirtualCyclist c(p, 1);
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses{};
  pulses[0] = {100.0, 500.0};  // 50000 nC > saturation
  std::vector<double> a;
  for (int k = 0; k < 40; ++k) {  // 5 ms steps, a pulse every 10th
    c.advance(0.005, k % 10 == 0 ? std::span<const devices::ChannelPulse>(pulses)
                                 : std::span<const devices::ChannelPulse>());
    a.push_back(c.activation(0));
  }
  EXPECT_EQ(a[10], 0.0);  // t = 55 ms < 60 ms
  // t = 100 ms: 40 ms of rise (the step starting at 60 ms sees the delayed pulse).
  EXPECT_NEAR(a[19], 1.0 - std::exp(-0.040 / 0.08), 1e-9);
  EXPECT_NEAR(a[39], 1.0 - std::exp(-0.140 / 0.08), 1e-9);
}

TEST(VirtualCyclist, RecruitmentHasThresholdAndSaturation) {
  CyclistParameters p = cyclist_preset("S1");
  p.muscles.resize(1);
  p.muscles[0].contraction_delay_s = 0.0;
  p.muscles[0].activation_time_constant_s = 1e-4;  // activation tracks excitation
  const double thr = p.muscles[0].threshold_charge_nC, sat = p.muscles[0].saturation_charge_nC;
  auto activation_after = [&](double current_mA, double width_us) {
    VirtualCyclist c(p, 1);
    std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses{};
    pulses[0] = {current_mA, width_us};
    c.advance(0.02, pulses);
    return c.activation(0);
  };
  EXPECT_EQ(activation_after(100.0, 0.9 * thr / 100.0), 0.0);
  EXPECT_NEAR(activation_after(100.0, 0.5 * (thr + sat) / 100.0), 0.5, 1e-6);
  EXPECT_NEAR(activation_after(100.0, 2.0 * sat / 100.0), 1.0, 1e-6);
  EXPECT_NEAR(activation_after(50.0, 0.5 * (thr + sat) / 50.0), 0.5, 1e-6);  // charge counts
}

TEST(VirtualCyclist, FrictionlessUnstimulatedLegsConserveEnergy) {
  // Checks the Lagrangian: with no friction, brake or noise, 1/2 M w^2 + V is constant
  // while the legs' weight speeds the crank up and down.
  CyclistParameters p = cyclist_preset("S2");
  p.static_friction_Nm = 0.0;
  p.viscous_friction_Nms = 0.0;
  p.nominal_resistance_Nms = 0.0;
  p.torque_noise_Nm = 0.0;
  p.crank_inertia_kgm2 = 0.05;  // light crank: large speed variation
  VirtualCyclist c(p, 1);
  c.start(0.3, 30.0);
  const LegDynamicsTable table(p);
  auto energy = [&]() {
    const double theta = c.true_crank_angle_rad();
    const LinkageSample s = table.at(theta);
    const double w = stim::rpm_to_rad_s(c.true_cadence_rpm());
    return 0.5 * (p.crank_inertia_kgm2 + s.inertia_kgm2) * w * w + s.potential_J;
  };
  const double e0 = energy();
  double w_min = 1e9, w_max = -1e9;
  for (int k = 0; k < 2000; ++k) {
    c.advance(0.005);
    EXPECT_NEAR(energy(), e0, 2e-3 * std::abs(e0) + 2e-3);
    w_min = std::min(w_min, c.true_cadence_rpm());
    w_max = std::max(w_max, c.true_cadence_rpm());
  }
  EXPECT_GT(w_max - w_min, 5.0);
}

TEST(VirtualCyclist, SameSeedSameRunOtherSeedOtherRun) {
  const VirtualSubject s = subject_preset("S1");
  const test::Trace a = run_open_loop(s, 400, constant(280), 42);
  const test::Trace b = run_open_loop(s, 400, constant(280), 42);
  const test::Trace c = run_open_loop(s, 400, constant(280), 43);
  EXPECT_EQ(a.cadence_rpm, b.cadence_rpm);
  EXPECT_NE(a.cadence_rpm, c.cadence_rpm);
}

TEST(VirtualCyclist, EncoderReadingIsTenBitQuantised) {
  const VirtualSubject s = subject_preset("S1");
  const test::Trace tr = run_open_loop(s, 200, constant(300), 4);
  const double q = stim::kTwoPi / 1024.0;
  for (double a : tr.angle_rad) {
    const double codes = a / q;
    EXPECT_NEAR(codes, std::round(codes), 1e-6);
    EXPECT_GE(a, 0.0);
    EXPECT_LT(a, stim::kTwoPi);
  }
}

TEST(VirtualCyclist, AdvanceAllocatesNothing) {
  const VirtualSubject s = subject_preset("S1");
  VirtualCyclist c(s.cyclist, 1);
  stim::StimulationPattern pattern(s.pattern);
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses{};
  c.start(0.0, 50.0);
  fesctl::testing::AllocationCounter counter;
  for (int k = 0; k < 200; ++k) {
    pattern.decide(c.crank_angle_rad(), c.cadence_rpm(), 300.0, pulses);
    c.advance(0.05, pulses);
    c.set_resistance(k < 100 ? 0.4 : 0.6);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(VirtualCyclist, StartsFromRestWhenStimulated) {
  const VirtualSubject s = subject_preset("S1");
  // At rest at 90 degrees (a push to a crank position where muscles are stimulated).
  const test::Trace tr = run_open_loop(s, 600, constant(350), 1, 0.0, [](int k, VirtualCyclist& c) {
    if (k == 0) c.start(stim::deg_to_rad(90.0), 0.0);
  });
  EXPECT_GT(mean(tr.true_cadence_rpm, 400, 600), 30.0);
}

TEST(VirtualCyclist, InvalidParametersAreNamed) {
  CyclistParameters p = cyclist_preset("S1");
  p.crank_inertia_kgm2 = -1.0;
  try {
    VirtualCyclist c(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("crank_inertia_kgm2"), std::string::npos);
  }
  p = cyclist_preset("S1");
  p.muscles[2].saturation_charge_nC = 10.0;
  EXPECT_THROW(VirtualCyclist c(p), std::invalid_argument);
  EXPECT_THROW(cyclist_preset("S7"), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::plants
