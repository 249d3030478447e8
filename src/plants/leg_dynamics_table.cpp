#include "fesctl/plants/leg_dynamics_table.hpp"

#include <cmath>
#include <numbers>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::plants {
namespace {

constexpr double kGravity_m_s2 = 9.81;
constexpr double kStep_rad = 1e-5;

struct LegPoint {
  double xt, yt, xs, ys;  // thigh and shank CoM
  double hip, shank;       // thigh elevation, shank absolute angle
  double knee;             // inner knee angle
};

LegPoint point(const CyclistParameters& p, double phi) {
  const stim::LegPose pose = stim::leg_pose(p.geometry, phi, Side::right);
  LegPoint q;
  q.xt = pose.hip.x + p.thigh_com_fraction * (pose.knee.x - pose.hip.x);
  q.yt = pose.hip.y + p.thigh_com_fraction * (pose.knee.y - pose.hip.y);
  q.xs = pose.knee.x + p.shank_com_fraction * (pose.ankle.x - pose.knee.x);
  q.ys = pose.knee.y + p.shank_com_fraction * (pose.ankle.y - pose.knee.y);
  q.hip = std::atan2(pose.knee.y - pose.hip.y, pose.knee.x - pose.hip.x);
  q.shank = std::atan2(pose.ankle.y - pose.knee.y, pose.ankle.x - pose.knee.x);
  q.knee = stim::knee_angle_rad(p.geometry, phi, Side::right);
  return q;
}

double potential(const CyclistParameters& p, const LegPoint& q) {
  return kGravity_m_s2 * (p.thigh_mass_kg * q.yt + p.shank_mass_kg * q.ys);
}

double inertia(const CyclistParameters& p, double phi) {
  const LegPoint a = point(p, phi - kStep_rad);
  const LegPoint b = point(p, phi + kStep_rad);
  const double h2 = 2.0 * kStep_rad;
  const double vxt = (b.xt - a.xt) / h2, vyt = (b.yt - a.yt) / h2;
  const double vxs = (b.xs - a.xs) / h2, vys = (b.ys - a.ys) / h2;
  const double wt = (b.hip - a.hip) / h2;
  const double ws = std::remainder(b.shank - a.shank, 2.0 * std::numbers::pi) / h2;
  const double rt = p.thigh_gyration_fraction * p.geometry.thigh_m;
  const double rs = p.shank_gyration_fraction * p.geometry.shank_m;
  return p.thigh_mass_kg * (vxt * vxt + vyt * vyt + rt * rt * wt * wt) +
         p.shank_mass_kg * (vxs * vxs + vys * vys + rs * rs * ws * ws);
}

}  // namespace

LegSample LegDynamicsTable::exact(const CyclistParameters& p, double phi) {
  const LegPoint a = point(p, phi - kStep_rad);
  const LegPoint b = point(p, phi + kStep_rad);
  const double h2 = 2.0 * kStep_rad;
  LegSample s;
  s.knee_arm = (b.knee - a.knee) / h2;
  s.hip_arm = (b.hip - a.hip) / h2;
  s.potential_J = potential(p, point(p, phi));
  s.dpotential_Nm = (potential(p, b) - potential(p, a)) / h2;
  s.inertia_kgm2 = inertia(p, phi);
  // Second-level difference with a larger step for dM/dphi (M itself is a difference).
  const double H = 1e-3;
  s.dinertia_kgm2 = (inertia(p, phi + H) - inertia(p, phi - H)) / (2.0 * H);
  return s;
}

LegDynamicsTable::LegDynamicsTable(const CyclistParameters& p) : samples_(kSamples + 1) {
  std::vector<LegSample> right(kSamples);
  for (int i = 0; i < kSamples; ++i) right[static_cast<std::size_t>(i)] = exact(p, stim::kTwoPi * i / kSamples);
  for (int i = 0; i <= kSamples; ++i) {
    const LegSample& r = right[static_cast<std::size_t>(i % kSamples)];
    const LegSample& l = right[static_cast<std::size_t>((i + kSamples / 2) % kSamples)];  // phi + pi
    LinkageSample& s = samples_[static_cast<std::size_t>(i)];
    s.knee_arm = {r.knee_arm, l.knee_arm};
    s.hip_arm = {r.hip_arm, l.hip_arm};
    s.potential_J = r.potential_J + l.potential_J;
    s.dpotential_Nm = r.dpotential_Nm + l.dpotential_Nm;
    s.inertia_kgm2 = r.inertia_kgm2 + l.inertia_kgm2;
    s.dinertia_kgm2 = r.dinertia_kgm2 + l.dinertia_kgm2;
  }
}

LinkageSample LegDynamicsTable::at(double crank_angle_rad) const noexcept {
  // floor + mask instead of fmod: the dynamics step calls this 4 times per millisecond.
  const double x = crank_angle_rad * (kSamples / stim::kTwoPi);
  if (!(std::abs(x) < 4.0e15)) return samples_[0];  // NaN, inf, absurd angles
  long long whole = static_cast<long long>(x);       // truncation, then floor by hand
  if (static_cast<double>(whole) > x) --whole;       // (std::floor is a libm call here)
  const std::size_t i = static_cast<std::size_t>(whole & (kSamples - 1));
  const double f = x - static_cast<double>(whole);
  const LinkageSample& a = samples_[i];
  const LinkageSample& b = samples_[i + 1];
  auto mix = [f](double u, double v) { return u + f * (v - u); };
  LinkageSample s;
  s.knee_arm = {mix(a.knee_arm[0], b.knee_arm[0]), mix(a.knee_arm[1], b.knee_arm[1])};
  s.hip_arm = {mix(a.hip_arm[0], b.hip_arm[0]), mix(a.hip_arm[1], b.hip_arm[1])};
  s.potential_J = mix(a.potential_J, b.potential_J);
  s.dpotential_Nm = mix(a.dpotential_Nm, b.dpotential_Nm);
  s.inertia_kgm2 = mix(a.inertia_kgm2, b.inertia_kgm2);
  s.dinertia_kgm2 = mix(a.dinertia_kgm2, b.dinertia_kgm2);
  return s;
}

}  // namespace fesctl::plants
