#include "fesctl/plants/leg_dynamics_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::plants {
namespace {

TEST(LegDynamicsTable, MomentArmsAreDerivativesOfTheLinkageAngles) {
  // Independent: central differences of (4.1) and (4.3) themselves with a larger step.
  const CyclistParameters p = cyclist_preset("S2");
  const LegDynamicsTable table(p);
  for (int i = 0; i < 72; ++i) {
    const double phi = stim::deg_to_rad(5.0 * i + 0.7);
    const double h = 1e-4;
    const double dk = (stim::knee_angle_rad(p.geometry, phi + h) - stim::knee_angle_rad(p.geometry, phi - h)) / (2 * h);
    const double dh = (stim::hip_angle_rad(p.geometry, phi + h) - stim::hip_angle_rad(p.geometry, phi - h)) / (2 * h);
    const LinkageSample s = table.at(phi);
    EXPECT_NEAR(s.knee_arm[0], dk, 2e-4) << 5.0 * i;
    EXPECT_NEAR(s.hip_arm[0], dh, 2e-4) << 5.0 * i;
    const double dkl = (stim::knee_angle_rad(p.geometry, phi + h, Side::left) -
                        stim::knee_angle_rad(p.geometry, phi - h, Side::left)) / (2 * h);
    EXPECT_NEAR(s.knee_arm[1], dkl, 2e-4) << 5.0 * i;
  }
}

TEST(LegDynamicsTable, TabulatedValuesMatchTheExactLinkage) {
  const CyclistParameters p = cyclist_preset("S1");
  const LegDynamicsTable table(p);
  for (int i = 0; i < 100; ++i) {
    const double phi = 0.0637 * i - 1.0;  // also negative and > 2 pi
    const LegSample r = LegDynamicsTable::exact(p, phi);
    const LegSample l = LegDynamicsTable::exact(p, phi + std::numbers::pi);
    const LinkageSample s = table.at(phi);
    EXPECT_NEAR(s.knee_arm[0], r.knee_arm, 1e-4);
    EXPECT_NEAR(s.hip_arm[1], l.hip_arm, 1e-4);
    EXPECT_NEAR(s.potential_J, r.potential_J + l.potential_J, 1e-4);
    EXPECT_NEAR(s.dpotential_Nm, r.dpotential_Nm + l.dpotential_Nm, 2e-3);
    EXPECT_NEAR(s.inertia_kgm2, r.inertia_kgm2 + l.inertia_kgm2, 1e-4);
    EXPECT_NEAR(table.at(phi + stim::kTwoPi).potential_J, s.potential_J, 1e-9);
  }
}

TEST(LegDynamicsTable, GravityOfTwoEqualLegsRepeatsEveryHalfTurn) {
  // V(phi) + V(phi + pi) has period pi: the legs' weight drives the ripple at twice the
  // cadence (thesis §4.6.2). The torque integrates to zero over a turn (conservative).
  const CyclistParameters p = cyclist_preset("S2");
  const LegDynamicsTable table(p);
  double work = 0.0, peak = 0.0;
  const int n = 3600;
  for (int i = 0; i < n; ++i) {
    const double phi = stim::kTwoPi * i / n;
    EXPECT_NEAR(table.at(phi).potential_J, table.at(phi + std::numbers::pi).potential_J, 1e-6);
    work += table.at(phi).dpotential_Nm * stim::kTwoPi / n;
    peak = std::max(peak, std::abs(table.at(phi).dpotential_Nm));
  }
  EXPECT_NEAR(work, 0.0, 1e-3);
  EXPECT_GT(peak, 1.0);  // N m: a visible ripple source
  // Potential energy by hand at phi = -phi_hc (right pedal nearest the hip) from the pose.
  const double phi = -p.geometry.hip_crank_slope_rad;
  const stim::LegPose pose = stim::leg_pose(p.geometry, phi);
  const double yt = pose.hip.y + p.thigh_com_fraction * (pose.knee.y - pose.hip.y);
  const double ys = pose.knee.y + p.shank_com_fraction * (pose.ankle.y - pose.knee.y);
  EXPECT_NEAR(LegDynamicsTable::exact(p, phi).potential_J, 9.81 * (p.thigh_mass_kg * yt + p.shank_mass_kg * ys), 1e-9);
}

}  // namespace
}  // namespace fesctl::plants
