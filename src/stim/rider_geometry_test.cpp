#include "fesctl/stim/rider_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::stim {
namespace {

double knee_from_pose(const LegPose& p) {
  const double ax = p.hip.x - p.knee.x, ay = p.hip.y - p.knee.y;
  const double bx = p.ankle.x - p.knee.x, by = p.ankle.y - p.knee.y;
  return std::acos((ax * bx + ay * by) / std::hypot(ax, ay) / std::hypot(bx, by));
}
double hip_from_pose(const LegPose& p) { return std::atan2(p.knee.y - p.hip.y, p.knee.x - p.hip.x); }

TEST(RiderGeometry, EquationsAgreeWithAnIndependentLinkageSolution) {
  // Octave: loop closure H + l_t (cos a, sin a) + l_s (cos b, sin b) = P(phi) solved with
  // fsolve for Table 4.2 (S2, trike I); knee = angle between K->H and K->P, hip = a.
  struct Row {
    double phi_deg, knee_deg, hip_deg;
  };
  const Row rows[] = {{0, 96.8401316442, 48.0860781861},
                      {45, 103.4649354723, 49.5847892515},
                      {90, 119.3261498494, 42.0485222054},
                      {200, 144.0537101808, 19.1714022391},
                      {300, 106.6996165618, 35.8887874765}};
  const RiderGeometry g;  // Table 4.2
  for (const Row& r : rows) {
    EXPECT_NEAR(rad_to_deg(knee_angle_rad(g, deg_to_rad(r.phi_deg))), r.knee_deg, 1e-7) << r.phi_deg;
    EXPECT_NEAR(rad_to_deg(hip_angle_rad(g, deg_to_rad(r.phi_deg))), r.hip_deg, 1e-7) << r.phi_deg;
  }
}

TEST(RiderGeometry, PoseByCircleIntersectionMatches4_1To4_3AllAround) {
  const RiderGeometry g{0.46, 0.50, 0.12, 0.80, deg_to_rad(-5.0)};
  for (int i = 0; i < 720; ++i) {
    const double phi = deg_to_rad(0.5 * i);
    for (Side side : {Side::right, Side::left}) {
      const LegPose p = leg_pose(g, phi, side);
      EXPECT_NEAR(std::hypot(p.knee.x - p.hip.x, p.knee.y - p.hip.y), g.thigh_m, 1e-12);
      EXPECT_NEAR(std::hypot(p.ankle.x - p.knee.x, p.ankle.y - p.knee.y), g.shank_m, 1e-12);
      EXPECT_NEAR(std::hypot(p.ankle.x, p.ankle.y), g.crank_m, 1e-12);
      EXPECT_NEAR(knee_from_pose(p), knee_angle_rad(g, phi, side), 1e-9) << 0.5 * i;
      EXPECT_NEAR(hip_from_pose(p), hip_angle_rad(g, phi, side), 1e-9) << 0.5 * i;
      EXPECT_NEAR(std::hypot(p.ankle.x - p.hip.x, p.ankle.y - p.hip.y),
                  hip_ankle_distance_m(g, leg_crank_angle(phi, side)), 1e-12);
    }
  }
  // The left leg is the right one half a turn later.
  EXPECT_NEAR(knee_angle_rad(g, 0.3, Side::left), knee_angle_rad(g, 0.3 + std::numbers::pi), 1e-12);
}

TEST(RiderGeometry, JointExtremaAndTable4_3Intervals) {
  const RiderGeometry g;
  const JointExtrema e = joint_extrema(g);
  // Knee: -phi_hc = 358 deg and pi - phi_hc = 178 deg (thesis after (4.3)).
  EXPECT_NEAR(rad_to_deg(e.right_knee_min), 358.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.right_knee_max), 178.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.left_knee_min), 178.0, 1e-9);
  // Hip: independent check by a 0.01 degree grid search on the circle-intersection pose.
  double best_min = 1e9, best_max = -1e9, arg_min = 0, arg_max = 0;
  for (int i = 0; i < 36000; ++i) {
    const double phi = deg_to_rad(0.01 * i);
    const double h = hip_from_pose(leg_pose(g, phi));
    if (h < best_min) best_min = h, arg_min = 0.01 * i;
    if (h > best_max) best_max = h, arg_max = 0.01 * i;
  }
  EXPECT_NEAR(rad_to_deg(e.right_hip_min), arg_min, 0.02);
  EXPECT_NEAR(rad_to_deg(e.right_hip_max), arg_max, 0.02);
  EXPECT_NEAR(rad_to_deg(e.right_hip_min), 195.97, 0.05);  // python grid on (4.3)
  EXPECT_NEAR(rad_to_deg(e.right_hip_max), 29.90, 0.05);
  const JointIntervals j = joint_intervals(g);
  EXPECT_NEAR(rad_to_deg(j.right_knee_extension.start_rad), 358.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(j.right_knee_extension.stop_rad), 178.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(j.left_hip_extension.start_rad), arg_max + 180.0, 0.02);
  // Fig. 4.13: hip flexion and extension intervals differ in size (194 vs 166 degrees).
  EXPECT_NEAR(rad_to_deg(crank_interval_length(j.right_hip_flexion.start_rad, j.right_hip_flexion.stop_rad)),
              360.0 - (195.97 - 29.90), 0.1);
  // The Table 6.1 intervals of S1 lie inside the geometric ones (right quadriceps 55-155 in
  // knee extension 358-178, right gluteus 90-180 in hip extension 30-196).
  EXPECT_TRUE(in_crank_interval(deg_to_rad(55), j.right_knee_extension.start_rad, j.right_knee_extension.stop_rad));
  EXPECT_TRUE(in_crank_interval(deg_to_rad(154.9), j.right_knee_extension.start_rad, j.right_knee_extension.stop_rad));
  EXPECT_TRUE(in_crank_interval(deg_to_rad(90), j.right_hip_extension.start_rad, j.right_hip_extension.stop_rad));
  EXPECT_TRUE(in_crank_interval(deg_to_rad(179.9), j.right_hip_extension.start_rad, j.right_hip_extension.stop_rad));
}

TEST(RiderGeometry, ProposedPatternUsesTheIntervalsMinusTheMargin) {
  PatternProposal o;
  o.margin_rad = deg_to_rad(20.0);
  const PatternSettings p = propose_pattern(RiderGeometry{}, o);
  ASSERT_EQ(p.channels.size(), 6u);
  EXPECT_EQ(p.channels[0].name, "right_quadriceps");
  EXPECT_NEAR(rad_to_deg(p.channels[0].start_rad), 18.0, 1e-9);   // 358 + 20
  EXPECT_NEAR(rad_to_deg(p.channels[0].stop_rad), 158.0, 1e-9);   // 178 - 20
  EXPECT_NEAR(rad_to_deg(p.channels[3].start_rad), 18.0, 1e-9);   // left hamstrings 358 -> 178
  EXPECT_EQ(p.channels[5].muscle, MuscleGroup::gluteus);
  EXPECT_EQ(p.channels[5].side, Side::left);
  o.margin_rad = deg_to_rad(100.0);
  EXPECT_THROW(propose_pattern(RiderGeometry{}, o), std::invalid_argument);
}

TEST(RiderGeometry, ValidateRejectsALinkageThatCannotClose) {
  RiderGeometry g;
  g.hip_crank_m = 0.95;  // 0.95 + 0.10 > 0.44 + 0.52
  try {
    g.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too short"), std::string::npos);
  }
  g = RiderGeometry{};
  g.thigh_m = 0.0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::stim
