#pragma once
// Swing-phase geometry of the virtual drop-foot experiment (Seel/Schauer/Raisch 2013 §3).
//
// The foot pitch angle theta is the angle of the foot with the horizontal in the
// sagittal plane (positive: toes up). At swing time s in [0, 1] the ankle is h(s) above
// the ground; the toes touch the ground once
//
//     h(s) + l_foot sin(theta) <= 0,   i.e. theta <= theta_c(s) = -asin(min(h/l_foot, 1))
//
// (l_foot: ankle-to-toe length). c(k) = theta_c(s_k) in normalised angle units is the
// toe-contact curve; the pass ends at the first sample with y(k) < c(k). The ankle
// height falls from toe-off (heel lifted) to heel strike with a clearance bump in
// between:
//
//     h(s) = h_end + (h_start - h_end)(1 - s)^2 + h_bump sin(pi s)
//
// Angles are normalised to the range [pitch_min_deg, pitch_max_deg] -> [0, 1] that §3
// scales the sensor signal to (min: the relaxed, plantarflexed foot; max: full
// dorsiflexion).
#include <vector>

namespace fesctl::plants {

struct FootSwingGeometry {
  double foot_length_m = 0.15;         ///< ankle to toe
  double ankle_height_start_m = 0.17;  ///< at toe-off
  double ankle_height_end_m = 0.03;    ///< at heel strike
  double ankle_height_bump_m = 0.03;   ///< clearance bump mid-swing
  double pitch_min_deg = -30.0;        ///< normalised angle 0
  double pitch_max_deg = 15.0;         ///< normalised angle 1
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;

  /// h(s) in m for s in [0, 1].
  double ankle_height_m(double s) const;
  /// theta_c(s) in rad.
  double toe_contact_pitch_rad(double s) const;
  /// Normalised angle of a pitch in rad, and back.
  double normalise_pitch(double pitch_rad) const;
  double pitch_rad(double normalised) const;
  /// c(k), k = 1..n: normalised toe-contact angle at s_k = k / n.
  std::vector<double> toe_contact_curve(int pass_length) const;
};

/// A natural swing-phase foot-angle template (normalised, k = 1..n at s_k = k/n): a
/// raised-cosine rise from `start` to `peak` over the first `rise_fraction` of the swing,
/// then a slow decline to `end` as the foot prepares for heel strike.
struct SwingReferenceShape {
  double start = 0.1;
  double peak = 0.7;
  double end = 0.62;
  double rise_fraction = 0.45;
  void validate() const;
  std::vector<double> samples(int pass_length) const;
};

}  // namespace fesctl::plants
