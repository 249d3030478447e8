#include "fesctl/stim/virtual_static_interval.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::stim {
namespace {

struct Journal {
  std::vector<double> t, angle, cadence, pw;
};

/// 60 rpm (2 pi rad/s) sampled every 50 ms: the angle steps 18 deg. A channel fires where
/// the rotated interval (4.4) holds the sampled angle: angle + T_L omega in [start, stop).
Journal constant_speed(int samples, double latency_s, double start_deg, double stop_deg) {
  Journal j;
  for (int k = 0; k < samples; ++k) {
    const double a = wrap_angle(deg_to_rad(18.0 * k));
    j.t.push_back(0.05 * k);
    j.angle.push_back(a);
    j.cadence.push_back(60.0);
    j.pw.push_back(
        in_crank_interval(a + latency_s * rpm_to_rad_s(60.0), deg_to_rad(start_deg), deg_to_rad(stop_deg))
            ? 200.0
            : 0.0);
  }
  return j;
}

TEST(VirtualStaticInterval, SampledPatternStartsLateAndStopsEarlyByHand) {
  // T_L = 0.1 s at 2 pi rad/s rotates by 36 deg; the interval 85-175 deg fires at the sampled
  // angles 18k with 18k + 36 in [85, 175): k = 3..7, i.e. 54..126 deg, each turn (20 samples).
  // Reversed: start 54 + 36 = 90 deg, stop 126 + 36 = 162 deg, length 72 deg (of 90).
  // 45 samples: turns k = 3..7 and 23..27; the burst at 43..44 runs into the record's end.
  const Journal j = constant_speed(45, 0.1, 85.0, 175.0);
  const auto v =
      virtual_static_intervals(j.t, j.angle, j.cadence, j.pw, 0.1, deg_to_rad(85.0), deg_to_rad(175.0));
  ASSERT_EQ(v.size(), 2u);
  for (const VirtualStaticInterval& c : v) {
    EXPECT_EQ(c.pulses, 5);
    EXPECT_NEAR(rad_to_deg(c.start_rad), 90.0, 1e-9);
    EXPECT_NEAR(rad_to_deg(c.stop_rad), 162.0, 1e-9);
    EXPECT_NEAR(rad_to_deg(c.length_rad), 72.0, 1e-9);
  }
  EXPECT_NEAR(v[0].first_pulse_t_s, 0.15, 1e-12);
  EXPECT_NEAR(v[1].last_pulse_t_s, 27 * 0.05, 1e-12);
}

TEST(VirtualStaticInterval, IntervalThroughZeroStaysContinuous) {
  // 320-30 deg without latency: pulses at 324, 342, 0, 18 deg (k = 18..21, 38..41) -> start
  // 324, stop 18 (kept near the specified stop 30, not 378), length 54 deg. The first burst
  // (k = 0, 1) is cut by the record's start.
  const Journal j = constant_speed(45, 0.0, 320.0, 30.0);
  const auto v =
      virtual_static_intervals(j.t, j.angle, j.cadence, j.pw, 0.0, deg_to_rad(320.0), deg_to_rad(30.0));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(rad_to_deg(v[0].start_rad), 324.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(v[0].stop_rad), 18.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(v[0].length_rad), 54.0, 1e-9);
}

TEST(VirtualStaticInterval, BadInputIsRefused) {
  const Journal j = constant_speed(10, 0.0, 90.0, 180.0);
  EXPECT_THROW((void)virtual_static_intervals(j.t, j.angle, j.cadence, j.pw, -0.1, 0.0, 1.0),
               std::invalid_argument);
  const std::vector<double> short_pw(3, 0.0);
  EXPECT_THROW((void)virtual_static_intervals(j.t, j.angle, j.cadence, short_pw, 0.1, 0.0, 1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::stim
