#include "fesctl/stim/stimulation_pattern.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "allocation_counter.hpp"
#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::stim {
namespace {

using Pulses = std::array<ChannelPulse, kMaxStimChannels>;

ChannelSettings channel(const char* name, int index, double start_deg, double stop_deg,
                        double current_mA, double latency_s) {
  ChannelSettings c;
  c.name = name;
  c.channel = index;
  c.start_rad = deg_to_rad(start_deg);
  c.stop_rad = deg_to_rad(stop_deg);
  c.current_mA = current_mA;
  c.latency_s = latency_s;
  return c;
}

PatternSettings one_channel(double start_deg, double stop_deg, double latency_s) {
  PatternSettings p;
  p.channels.push_back(channel("right_quadriceps", 0, start_deg, stop_deg, 40.0, latency_s));
  return p;
}

TEST(StimulationPattern, LatencyRotationMatchesEquation4_4) {
  // Table 5.6 right quadriceps 60-185 degrees. Hand: 50 rpm = 300 deg/s; T_L = 130 ms
  // gives T_L omega = 39 degrees, so (4.4) yields 21-146 degrees.
  StimulationPattern pattern(one_channel(60, 185, 0.130));
  const std::array<double, 2> at50 = pattern.dynamic_interval(0, 50.0);
  EXPECT_NEAR(rad_to_deg(at50[0]), 21.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(at50[1]), 146.0, 1e-9);
  // Zero cadence: the static pattern. 43.3 rpm, T_L = 150 ms: 259.8 deg/s * 0.15 = 38.97 deg.
  EXPECT_NEAR(rad_to_deg(pattern.dynamic_interval(0, 0.0)[0]), 60.0, 1e-9);
  StimulationPattern slow(one_channel(10, 85, 0.150));
  EXPECT_NEAR(rad_to_deg(slow.dynamic_interval(0, 43.3)[0]), 360.0 + 10.0 - 38.97, 1e-9);
  EXPECT_NEAR(rad_to_deg(slow.dynamic_interval(0, 43.3)[1]), 85.0 - 38.97, 1e-9);
}

TEST(StimulationPattern, HandComputedDecisionsOnTheTrike) {
  // 50 rpm, Ts = 50 ms: Delta phi = 15 degrees (seed 000 §2.3). Sampled angles 7, 22, 37,
  // ... degrees. With T_L = 0 the interval 60-185 is hit by 67, 82, ..., 172: 8 pulses, the
  // first 7 degrees late and the last 13 degrees early (thesis Fig. 4.15 interval C).
  StimulationPattern pattern(one_channel(60, 185, 0.0));
  Pulses out{};
  std::vector<double> pulse_angles_deg;
  for (int k = 0; k < 24; ++k) {
    const double angle_deg = 7.0 + 15.0 * k;
    if (pattern.decide(deg_to_rad(angle_deg), 50.0, 250.0, out) > 0) {
      pulse_angles_deg.push_back(angle_deg);
      EXPECT_EQ(out[0].pulse_width_us, 250.0);
      EXPECT_EQ(out[0].current_mA, 40.0);
    }
    for (int c = 1; c < kMaxStimChannels; ++c) EXPECT_EQ(out[c].pulse_width_us, 0.0);
  }
  ASSERT_EQ(pulse_angles_deg.size(), 8u);
  EXPECT_EQ(pulse_angles_deg.front(), 67.0);
  EXPECT_EQ(pulse_angles_deg.back(), 172.0);
}

TEST(StimulationPattern, SamplingShortensAndJittersTheIntervals) {
  // Constant 43.3 rpm (thesis Fig. 4.16), T_L = 130 ms, 50 ms decisions, 16+ cycles with a
  // non-commensurate phase: per cycle the first pulse lies in [start, start + dphi), the
  // last in [stop - dphi, stop) of the rotated interval, and on average the pulsed range
  // last - first is L - dphi (hand: first = start + u dphi with u uniform, see Fig. 4.15/4.19).
  const double cadence_rpm = 43.3;
  const double dphi_deg = cadence_rpm * 6.0 * 0.05;  // 12.99 degrees
  StimulationPattern pattern(one_channel(60, 185, 0.130));
  const std::array<double, 2> rotated = pattern.dynamic_interval(0, cadence_rpm);
  const double start_deg = rad_to_deg(rotated[0]);
  const double stop_deg = rad_to_deg(rotated[1]);
  Pulses out{};
  double angle_deg = 3.21;
  double first = -1, last = -1, length_sum = 0, first_min = 1e9, first_max = -1e9;
  int cycles = 0;
  bool in_run = false;
  for (int k = 0; k < 20000; ++k, angle_deg += dphi_deg) {
    const double a = std::fmod(angle_deg, 360.0);
    const bool fired = pattern.decide(deg_to_rad(a), cadence_rpm, 300.0, out) > 0;
    if (fired && !in_run) first = a;
    if (fired) last = a;
    if (!fired && in_run) {
      EXPECT_GE(first, start_deg - 1e-9);
      EXPECT_LT(first, start_deg + dphi_deg);
      EXPECT_GE(last, stop_deg - dphi_deg - 1e-9);
      EXPECT_LT(last, stop_deg);
      first_min = std::min(first_min, first - start_deg);
      first_max = std::max(first_max, first - start_deg);
      length_sum += last - first;
      ++cycles;
    }
    in_run = fired;
  }
  ASSERT_GT(cycles, 500);
  EXPECT_NEAR(length_sum / cycles, 125.0 - dphi_deg, 0.2);
  EXPECT_GT(first_max - first_min, 0.9 * dphi_deg);  // the cycle-to-cycle jitter of Fig. 4.19
}

TEST(StimulationPattern, ErgometerChecksEvery5msAndPulsesEvery50ms) {
  // Thesis §5.5.3: checks every 5 ms, a channel fires as soon as the angle enters its
  // interval and then every stimulation period (10 checks = 20 Hz).
  PatternSettings p = one_channel(60, 185, 0.0);
  p.decision_period_s = 0.005;
  p.stimulation_period_decisions = 10;
  StimulationPattern pattern(p);
  Pulses out{};
  // 40 rpm = 240 deg/s = 1.2 degrees per 5 ms; start at 50 degrees.
  std::vector<int> pulse_ticks;
  for (int k = 0; k < 120; ++k) {
    if (pattern.decide(deg_to_rad(50.0 + 1.2 * k), 40.0, 200.0, out) > 0) pulse_ticks.push_back(k);
  }
  // Hand: 50 + 1.2 k >= 60 first at k = 9 (60.8 deg, 0.8 deg late instead of up to 9.6
  // on the trike); then k = 19, 29, ..., while 50 + 1.2 k < 185 (k <= 112).
  ASSERT_FALSE(pulse_ticks.empty());
  EXPECT_EQ(pulse_ticks.front(), 9);
  EXPECT_EQ(pulse_ticks.back(), 109);
  EXPECT_EQ(pulse_ticks.size(), 11u);
}

TEST(StimulationPattern, ReactivationIsInhibitedForOneStimulationPeriod) {
  // A noisy angle around the start boundary (60 deg) at 5 ms checks: in, out, in, ...
  PatternSettings p = one_channel(60, 185, 0.0);
  p.decision_period_s = 0.005;
  p.stimulation_period_decisions = 10;
  const std::vector<double> angles_deg = {61, 59, 61, 59, 61, 61, 61, 61, 61, 61, 61, 61, 61, 61, 61};
  auto pulses_at = [&](bool inhibit) {
    p.inhibit_reactivation = inhibit;
    StimulationPattern pattern(p);
    Pulses out{};
    std::vector<int> ticks;
    for (std::size_t k = 0; k < angles_deg.size(); ++k) {
      if (pattern.decide(deg_to_rad(angles_deg[k]), 0.0, 200.0, out) > 0) ticks.push_back(static_cast<int>(k));
    }
    return ticks;
  };
  // Hand: pulse at tick 0; left at tick 3 (last exit). With inhibition re-activation is
  // possible from tick 3 + 10 = 13; without, the activation restarts at tick 4 and the
  // next pulse waits only for the 10-tick spacing (tick 10).
  EXPECT_EQ(pulses_at(true), (std::vector<int>{0, 13}));
  EXPECT_EQ(pulses_at(false), (std::vector<int>{0, 10}));
}

TEST(StimulationPattern, OnsetRampOverThreePulses) {
  PatternSettings p = one_channel(0, 180, 0.0);
  p.onset_ramp_pulses = 3;
  StimulationPattern pattern(p);
  Pulses out{};
  std::vector<double> widths;
  for (int k = 0; k < 6; ++k) {
    pattern.decide(deg_to_rad(10.0 * k), 10.0, 400.0, out);
    widths.push_back(out[0].pulse_width_us);
  }
  // Hand (§5.5.2 ramp as defined in the header): 400 * 1/4, 2/4, 3/4, then 400.
  EXPECT_EQ(widths, (std::vector<double>{100, 200, 300, 400, 400, 400}));
  // Leaving and re-entering restarts the ramp.
  pattern.decide(deg_to_rad(200.0), 10.0, 400.0, out);
  pattern.decide(deg_to_rad(10.0), 10.0, 400.0, out);
  EXPECT_EQ(out[0].pulse_width_us, 100.0);
}

TEST(StimulationPattern, WrappingIntervalAndChannelMapping) {
  // Table 6.1 left gluteus 270-0 on stimulator channel 5.
  PatternSettings p;
  p.channels.push_back(channel("left_gluteus", 5, 270, 0, 80, 0.0));
  StimulationPattern pattern(p);
  Pulses out{};
  EXPECT_EQ(pattern.decide(deg_to_rad(350.0), 0.0, 100.0, out), 1);
  EXPECT_EQ(out[5].current_mA, 80.0);
  EXPECT_EQ(out[5].pulse_width_us, 100.0);
  EXPECT_EQ(pattern.decide(deg_to_rad(5.0), 0.0, 100.0, out), 0);
  EXPECT_EQ(out[5].pulse_width_us, 0.0);
}

TEST(StimulationPattern, PropertyNoPulseEverExceedsItsLimitsOrFrequency) {
  PatternSettings p;
  p.channels.push_back(channel("right_quadriceps", 0, 55, 155, 90, 0.15));
  p.channels.push_back(channel("left_quadriceps", 1, 235, 335, 80, 0.15));
  p.channels.push_back(channel("left_gluteus", 7, 270, 0, 80, 0.15));
  for (ChannelSettings& c : p.channels) c.limits.max_pulse_width_us = 320.0;
  p.decision_period_s = 0.005;
  p.stimulation_period_decisions = 10;
  StimulationPattern pattern(p);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> width(-200.0, 2000.0);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::uniform_real_distribution<double> cadence(-20.0, 120.0);
  std::array<int, kMaxStimChannels> last_pulse{};
  last_pulse.fill(-1000);
  Pulses out{};
  double angle = 0.0;
  for (int k = 0; k < 200000; ++k) {
    double w = width(rng);
    if (k % 101 == 0) w = std::numeric_limits<double>::quiet_NaN();
    if (k % 103 == 0) w = std::numeric_limits<double>::infinity();
    angle += 0.02 + jitter(rng);  // noisy, sometimes backwards
    pattern.decide(angle, cadence(rng), w, out);
    for (int c = 0; c < kMaxStimChannels; ++c) {
      ASSERT_TRUE(within_limits(out[c], p.channels[0].limits));
      if (out[c].pulse_width_us > 0.0) {
        ASSERT_GE(k - last_pulse[c], 10) << "channel " << c << " pulsed above 20 Hz";
        last_pulse[c] = k;
      }
    }
  }
}

TEST(StimulationPattern, NaNInputsFireNothing) {
  StimulationPattern pattern(one_channel(0, 180, 0.1));
  Pulses out{};
  EXPECT_EQ(pattern.decide(1.0, 50.0, 300.0, out), 1);
  EXPECT_EQ(pattern.decide(std::numeric_limits<double>::quiet_NaN(), 50.0, 300.0, out), 0);
  EXPECT_FALSE(pattern.active(0));
  EXPECT_EQ(pattern.decide(1.0, std::numeric_limits<double>::quiet_NaN(), 300.0, out), 0);
}

TEST(StimulationPattern, DecideAllocatesNothing) {
  PatternSettings p;
  for (int c = 0; c < 6; ++c) p.channels.push_back(channel("c", c, 60.0 * c, 60.0 * c + 90, 50, 0.13));
  StimulationPattern pattern(p);
  Pulses out{};
  fesctl::testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) pattern.decide(0.26 * k, 50.0, 250.0, out);
  EXPECT_EQ(counter.count(), 0u);
}

TEST(StimulationPattern, ValidateNamesTheOffendingValue) {
  auto message = [](PatternSettings p) {
    try {
      StimulationPattern pattern(std::move(p));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PatternSettings p = one_channel(60, 185, 0.13);
  p.channels[0].current_mA = 150.0;
  EXPECT_NE(message(p).find("'right_quadriceps' current_mA 150"), std::string::npos) << message(p);
  p = one_channel(60, 185, 0.13);
  p.channels.push_back(p.channels[0]);
  EXPECT_NE(message(p).find("used twice"), std::string::npos);
  p = one_channel(60, 185, 0.13);
  p.decision_period_s = 0.005;  // 200 Hz with one decision per period
  EXPECT_NE(message(p).find("max_frequency_Hz"), std::string::npos);
  p = one_channel(60, 185, -0.1);
  EXPECT_NE(message(p).find("latency_s"), std::string::npos);
  p = one_channel(60, 185, 0.1);
  p.channels[0].channel = 8;
  EXPECT_NE(message(p).find("channel must be in 0..7, got 8"), std::string::npos);
}

}  // namespace
}  // namespace fesctl::stim
