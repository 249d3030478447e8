#include "fesctl/stim/rider_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::stim {
namespace {

double safe_acos(double x) noexcept { return std::acos(std::clamp(x, -1.0, 1.0)); }

void require_positive(const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string("RiderGeometry.") + field +
                                " must be finite and > 0, got " + std::to_string(v));
  }
}

// Golden-section refinement of a minimum of f around x0 (bracket +- h).
template <class F>
double refine_minimum(F f, double x0, double h) {
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = x0 - h;
  double b = x0 + h;
  double c = b - ratio * (b - a);
  double d = a + ratio * (b - a);
  for (int i = 0; i < 80; ++i) {
    if (f(c) < f(d)) {
      b = d;
    } else {
      a = c;
    }
    c = b - ratio * (b - a);
    d = a + ratio * (b - a);
  }
  return 0.5 * (a + b);
}

template <class F>
double argmin_on_circle(F f) {
  constexpr int kGrid = 3600;
  double best = 0.0;
  double best_value = f(0.0);
  for (int i = 1; i < kGrid; ++i) {
    const double x = kTwoPi * i / kGrid;
    const double v = f(x);
    if (v < best_value) {
      best_value = v;
      best = x;
    }
  }
  return wrap_angle(refine_minimum(f, best, kTwoPi / kGrid));
}

}  // namespace

void RiderGeometry::validate() const {
  require_positive("thigh_m", thigh_m);
  require_positive("shank_m", shank_m);
  require_positive("crank_m", crank_m);
  require_positive("hip_crank_m", hip_crank_m);
  if (!std::isfinite(hip_crank_slope_rad)) {
    throw std::invalid_argument("RiderGeometry.hip_crank_slope_rad must be finite");
  }
  if (crank_m >= hip_crank_m) {
    throw std::invalid_argument("RiderGeometry.crank_m " + std::to_string(crank_m) +
                                " must be shorter than hip_crank_m " + std::to_string(hip_crank_m));
  }
  if (hip_crank_m + crank_m > thigh_m + shank_m) {
    throw std::invalid_argument("RiderGeometry: the leg (thigh_m + shank_m = " +
                                std::to_string(thigh_m + shank_m) +
                                ") is too short to reach the far pedal (hip_crank_m + crank_m = " +
                                std::to_string(hip_crank_m + crank_m) + ")");
  }
  if (std::abs(thigh_m - shank_m) > hip_crank_m - crank_m) {
    throw std::invalid_argument("RiderGeometry: |thigh_m - shank_m| = " +
                                std::to_string(std::abs(thigh_m - shank_m)) +
                                " exceeds the nearest pedal distance hip_crank_m - crank_m = " +
                                std::to_string(hip_crank_m - crank_m));
  }
}

double leg_crank_angle(double crank_angle_rad, Side side) noexcept {
  return side == Side::left ? crank_angle_rad + std::numbers::pi : crank_angle_rad;
}

double hip_ankle_distance_m(const RiderGeometry& g, double phi) noexcept {
  const double l_hc = g.hip_crank_m;
  const double l_c = g.crank_m;
  return std::sqrt(l_hc * l_hc + l_c * l_c - 2.0 * l_hc * l_c * std::cos(phi + g.hip_crank_slope_rad));
}

double knee_angle_rad(const RiderGeometry& g, double crank_angle_rad, Side side) noexcept {
  const double phi = leg_crank_angle(crank_angle_rad, side);
  const double lt = g.thigh_m, ls = g.shank_m, lc = g.crank_m, lhc = g.hip_crank_m;
  // (4.1), second form.
  return safe_acos((lt * lt + ls * ls - lc * lc - lhc * lhc) / (2.0 * lt * ls) +
                   lc * lhc / (lt * ls) * std::cos(phi + g.hip_crank_slope_rad));
}

double hip_angle_rad(const RiderGeometry& g, double crank_angle_rad, Side side) noexcept {
  const double phi = leg_crank_angle(crank_angle_rad, side);
  const double lt = g.thigh_m, ls = g.shank_m, lc = g.crank_m, lhc = g.hip_crank_m;
  const double lha = hip_ankle_distance_m(g, phi);  // (4.2)
  const double knee_hip_ankle = safe_acos((-ls * ls + lt * lt + lha * lha) / (2.0 * lt * lha));
  const double ankle_hip_crank = safe_acos((-lc * lc + lhc * lhc + lha * lha) / (2.0 * lhc * lha));
  const double s = std::numbers::pi - wrap_angle(phi + g.hip_crank_slope_rad);
  const double sign = s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
  return knee_hip_ankle + g.hip_crank_slope_rad + sign * ankle_hip_crank;  // (4.3)
}

LegPose leg_pose(const RiderGeometry& g, double crank_angle_rad, Side side) noexcept {
  const double phi = leg_crank_angle(crank_angle_rad, side);
  LegPose pose;
  pose.hip = {-g.hip_crank_m * std::cos(g.hip_crank_slope_rad),
              -g.hip_crank_m * std::sin(g.hip_crank_slope_rad)};
  pose.ankle = {-g.crank_m * std::cos(phi), g.crank_m * std::sin(phi)};
  // Knee: intersection of the circles (hip, l_t) and (ankle, l_s) on the left of the
  // direction hip -> ankle (knee above the hip-ankle line).
  const double dx = pose.ankle.x - pose.hip.x;
  const double dy = pose.ankle.y - pose.hip.y;
  const double d = std::hypot(dx, dy);
  const double a = (g.thigh_m * g.thigh_m - g.shank_m * g.shank_m + d * d) / (2.0 * d);
  const double h = std::sqrt(std::max(0.0, g.thigh_m * g.thigh_m - a * a));
  const double ux = dx / d, uy = dy / d;
  pose.knee = {pose.hip.x + a * ux - h * uy, pose.hip.y + a * uy + h * ux};
  return pose;
}

JointExtrema joint_extrema(const RiderGeometry& g) {
  g.validate();
  JointExtrema e;
  // Knee extrema where cos(phi + phi_hc) = +-1 in (4.1).
  e.right_knee_min = wrap_angle(-g.hip_crank_slope_rad);
  e.right_knee_max = wrap_angle(std::numbers::pi - g.hip_crank_slope_rad);
  e.right_hip_min = argmin_on_circle([&g](double x) { return hip_angle_rad(g, x); });
  e.right_hip_max = argmin_on_circle([&g](double x) { return -hip_angle_rad(g, x); });
  e.left_knee_min = wrap_angle(e.right_knee_min + std::numbers::pi);
  e.left_knee_max = wrap_angle(e.right_knee_max + std::numbers::pi);
  e.left_hip_min = wrap_angle(e.right_hip_min + std::numbers::pi);
  e.left_hip_max = wrap_angle(e.right_hip_max + std::numbers::pi);
  return e;
}

JointIntervals joint_intervals(const RiderGeometry& g) {
  const JointExtrema e = joint_extrema(g);
  JointIntervals j;
  // Table 4.3: extension runs from the minimum to the maximum of the knee angle; hip
  // extension from the maximum to the minimum of the hip angle. (The printed right hip
  // extension interval (phi_rh,max, phi_lh,min) is read as (phi_rh,max, phi_rh,min), the
  // only reading consistent with Fig. 4.13 and the left-side row.)
  j.right_knee_extension = {e.right_knee_min, e.right_knee_max};
  j.right_knee_flexion = {e.right_knee_max, e.right_knee_min};
  j.left_knee_extension = {e.left_knee_min, e.left_knee_max};
  j.left_knee_flexion = {e.left_knee_max, e.left_knee_min};
  j.right_hip_flexion = {e.right_hip_min, e.right_hip_max};
  j.right_hip_extension = {e.right_hip_max, e.right_hip_min};
  j.left_hip_flexion = {e.left_hip_min, e.left_hip_max};
  j.left_hip_extension = {e.left_hip_max, e.left_hip_min};
  return j;
}

PatternSettings propose_pattern(const RiderGeometry& g, const PatternProposal& o) {
  if (!std::isfinite(o.margin_rad) || o.margin_rad < 0.0) {
    throw std::invalid_argument("PatternProposal.margin_rad must be finite and >= 0, got " +
                                std::to_string(o.margin_rad));
  }
  const JointIntervals j = joint_intervals(g);
  PatternSettings p;
  auto add = [&](const char* name, MuscleGroup m, Side s, CrankInterval in, double current) {
    if (2.0 * o.margin_rad >= crank_interval_length(in.start_rad, in.stop_rad)) {
      throw std::invalid_argument(std::string("PatternProposal.margin_rad ") +
                                  std::to_string(o.margin_rad) + " leaves nothing of the " +
                                  name + " interval");
    }
    ChannelSettings c;
    c.name = name;
    c.muscle = m;
    c.side = s;
    c.channel = static_cast<int>(p.channels.size());
    c.start_rad = wrap_angle(in.start_rad + o.margin_rad);
    c.stop_rad = wrap_angle(in.stop_rad - o.margin_rad);
    c.current_mA = current;
    c.latency_s = o.latency_s;
    p.channels.push_back(c);
  };
  add("right_quadriceps", MuscleGroup::quadriceps, Side::right, j.right_knee_extension, o.quadriceps_current_mA);
  add("left_quadriceps", MuscleGroup::quadriceps, Side::left, j.left_knee_extension, o.quadriceps_current_mA);
  add("right_hamstrings", MuscleGroup::hamstrings, Side::right, j.right_knee_flexion, o.hamstrings_current_mA);
  add("left_hamstrings", MuscleGroup::hamstrings, Side::left, j.left_knee_flexion, o.hamstrings_current_mA);
  if (o.with_gluteus) {
    add("right_gluteus", MuscleGroup::gluteus, Side::right, j.right_hip_extension, o.gluteus_current_mA);
    add("left_gluteus", MuscleGroup::gluteus, Side::left, j.left_hip_extension, o.gluteus_current_mA);
  }
  p.validate();
  return p;
}

}  // namespace fesctl::stim
