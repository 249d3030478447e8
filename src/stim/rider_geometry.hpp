#pragma once
// Rider-trike geometry as a five-bar linkage (Schauer thesis §4.4.3, Fig. 4.12, (4.1)-(4.3)).
//
// Links: thigh l_t (hip H to knee K), shank l_s (knee to ankle/pedal axis P, the ankle is
// fixed by the orthosis), crank arm l_c (crank axis C to P). The hip sits at distance
// l_hc from C, on a line with slope phi_hc. The crank angle phi counts in the cycling
// direction; phi = 0 when the arms are horizontal and the right crank points to the hip.
// By symmetry the right leg alone is analysed; the left leg is the right one at phi + pi.
//
//   knee angle (4.1):   phi_k = arccos((l_t^2 + l_s^2 - l_c^2 - l_hc^2) / (2 l_t l_s)
//                                      + l_c l_hc / (l_t l_s) cos(phi + phi_hc))
//   hip-ankle (4.2):    l_ha  = sqrt(l_hc^2 + l_c^2 - 2 l_hc l_c cos(phi + phi_hc))
//   hip angle (4.3):    phi_h = arccos((l_t^2 + l_ha^2 - l_s^2) / (2 l_t l_ha)) + phi_hc
//                               + sign(pi - ((phi + phi_hc) mod 2 pi))
//                                 arccos((l_hc^2 + l_ha^2 - l_c^2) / (2 l_hc l_ha))
//
// phi_k is the inner knee angle (pi = straight leg); phi_h is the elevation of the thigh
// above the horizontal, so hip flexion increases phi_h. The Cartesian pose (pose()) solves
// the same linkage independently by intersecting circles, in a frame with x pointing from
// the hip towards the crank and y up: C = (0, 0), H = -l_hc (cos phi_hc, sin phi_hc),
// P = l_c (-cos phi, sin phi) for the right leg (the hip lies slightly below the crank
// axis, as on a recumbent trike).
//
// Default dimensions: thesis Table 4.2 (subject S2 on trike I).
#include <array>

#include "fesctl/config/option.hpp"
#include "fesctl/stim/crank_angle.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::stim {

struct RiderGeometry {
  double thigh_m = 0.44;                    ///< l_t
  double shank_m = 0.52;                    ///< l_s
  double crank_m = 0.10;                    ///< l_c
  double hip_crank_m = 0.82;                ///< l_hc
  double hip_crank_slope_rad = deg_to_rad(2.0);  ///< phi_hc

  /// The [geometry] table of a subject file (config/option.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(thigh_m).at_most(2).above(0).in_unit("m").doc("l_t (4.1)"));
    a->Visit(FESCTL_NVP(shank_m).at_most(2).above(0).in_unit("m").doc("l_s"));
    a->Visit(FESCTL_NVP(crank_m).at_most(2).above(0).in_unit("m").doc("l_c"));
    a->Visit(FESCTL_NVP(hip_crank_m).at_most(2).above(0).in_unit("m").doc("l_hc, hip to crank axis"));
    a->Visit(config::option("hip_crank_slope_deg", &hip_crank_slope_rad)
                 .scaled(57.295779513082320876798)
                 .at_least(-90)
                 .at_most(90)
                 .in_unit("deg")
                 .doc("phi_hc, slope of the hip-crank line"));
  }
  /// Throws std::invalid_argument naming the field and value: non-positive lengths, or a
  /// linkage that cannot close for every crank angle (|l_t - l_s| <= l_hc - l_c and
  /// l_hc + l_c <= l_t + l_s are required).
  void validate() const;
};

/// Right-leg angle of a leg on `side` at crank angle phi (left = phi + pi).
double leg_crank_angle(double crank_angle_rad, Side side) noexcept;
/// (4.2): distance hip - ankle of the right leg.
double hip_ankle_distance_m(const RiderGeometry& g, double crank_angle_rad) noexcept;
/// (4.1): inner knee angle of the leg on `side`.
double knee_angle_rad(const RiderGeometry& g, double crank_angle_rad, Side side = Side::right) noexcept;
/// (4.3): hip angle (thigh elevation above horizontal) of the leg on `side`.
double hip_angle_rad(const RiderGeometry& g, double crank_angle_rad, Side side = Side::right) noexcept;

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};
/// Joint positions of one leg, by circle intersection (independent of (4.1)-(4.3)).
struct LegPose {
  Point2 hip;
  Point2 knee;
  Point2 ankle;  ///< = pedal axis
};
LegPose leg_pose(const RiderGeometry& g, double crank_angle_rad, Side side = Side::right) noexcept;

/// Crank angles of the joint extrema (thesis §4.4.3 after (4.3)), each in [0, 2 pi).
/// Knee: analytic (-phi_hc and pi - phi_hc); hip: numeric search on (4.3).
struct JointExtrema {
  double right_knee_min = 0, right_knee_max = 0, left_knee_min = 0, left_knee_max = 0;
  double right_hip_min = 0, right_hip_max = 0, left_hip_min = 0, left_hip_max = 0;
};
JointExtrema joint_extrema(const RiderGeometry& g);

/// Crank-angle interval [start, stop) in the cycling direction.
struct CrankInterval {
  double start_rad = 0;
  double stop_rad = 0;
};
/// Flexion/extension intervals of Table 4.3 / Fig. 4.13.
struct JointIntervals {
  CrankInterval right_knee_extension, right_knee_flexion, left_knee_extension, left_knee_flexion;
  CrankInterval right_hip_extension, right_hip_flexion, left_hip_extension, left_hip_flexion;
};
JointIntervals joint_intervals(const RiderGeometry& g);

/// Options for a first pattern proposed from the geometry.
struct PatternProposal {
  /// Part of each interval left out at both ends (the thesis keeps only the sub-interval
  /// with good drive torque and little co-activation).
  double margin_rad = 0.0;
  double quadriceps_current_mA = 80.0;
  double hamstrings_current_mA = 80.0;
  double gluteus_current_mA = 70.0;
  double latency_s = 0.13;
  bool with_gluteus = true;
};
/// Channels: right/left quadriceps on knee extension, right/left hamstrings on knee flexion,
/// right/left gluteus on hip extension (Table 4.3), channels 0..5 in that order.
PatternSettings propose_pattern(const RiderGeometry& g, const PatternProposal& options = {});

}  // namespace fesctl::stim
