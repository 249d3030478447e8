#pragma once
// Parameters of the virtual knee (Schauer & Hunt, IFAC 2000, seed 003 §2): a seated subject,
// the unloaded shank-foot free to swing about the knee, the quadriceps stimulated through
// one electrode pair with a fixed current at 20 Hz, the pulse width as control signal, and
// the knee angle from an electrogoniometer normalised to Theta in [0, 1] (0 rest, 1 full
// extension). The equations are in knee_model.hpp; docs/knee.md derives the numbers.
#include <string>

namespace fesctl::plants {

struct KneeParameters {
  std::string name = "custom";
  /// Sampling and stimulation (§2: Ts = 100 ms, f = 20 Hz, pulse widths 0..500 us).
  double Ts_s = 0.1;
  double pulse_period_s = 0.05;
  double max_pulse_width_us = 500.0;
  double current_mA = 60.0;                 ///< Fig. 3: I = 60 mA
  /// Knee extension phi (rad) from the hanging shank; Theta = phi / full_extension_rad.
  double full_extension_rad = 1.7453292519943295;  ///< 100 degrees
  // Shank-foot pendulum.
  double inertia_kgm2 = 0.40;               ///< about the knee axis
  double gravity_moment_Nm = 8.80;          ///< m g l_c: m = 3.6 kg at l_c = 0.249 m
  /// Passive viscoelastic moment, stiffening towards extension with E = exp(lambda (phi - phi_full)):
  ///   M_pass = k_e (E - E(0)) + (d_0 + d_e E) phi'
  double elastic_moment_Nm = 0.1176;        ///< k_e
  double passive_exponent_per_rad = 6.092;  ///< lambda
  double viscous_Nms = 0.10;                ///< d_0
  double extension_viscous_Nms = 38.11;     ///< d_e
  /// Hard end stop beyond full extension (Theta > 1): stiffness per rad of hyperextension.
  double end_stop_stiffness_Nm_per_rad = 200.0;
  // Quadriceps.
  double max_moment_Nm = 36.71;             ///< full recruitment, fresh, at the optimal angle
  /// Recruitment over the charge q = I * pw (mA * us = nC): a smooth threshold (toe of width
  /// toe_charge_nC) followed by a saturating rise, r = 1 - exp(-softplus(q - q_thr) / q_sat).
  double threshold_charge_nC = 1965.0;      ///< 32.75 us at 60 mA
  double toe_charge_nC = 300.0;             ///< 5 us at 60 mA
  double saturation_charge_nC = 21908.0;    ///< 365.1 us at 60 mA
  /// Moment-angle factor G = exp(-((Theta - Theta_opt) / width)^2): the knee-extensor moment
  /// peaks at mid-range and falls towards full extension (muscle length and moment arm).
  double optimal_angle = 0.5;               ///< Theta_opt
  double moment_angle_width = 0.45;
  /// Force-velocity (linear, as the virtual cyclist): factor clamp(1 - v / v_max, 0, max_lengthening).
  double max_shortening_velocity_rad_s = 4.364;
  double max_lengthening_factor = 1.3;
  /// Electromechanical delay and activation/relaxation time constants.
  double contraction_delay_s = 0.05;
  double activation_time_constant_s = 0.04;
  double relaxation_time_constant_s = 0.04;
  /// Fatigue of the fitness f (muscle_dynamics.hpp); fatigue_time_constant_s = 0 disables it.
  double fatigue_time_constant_s = 600.0;
  double recovery_time_constant_s = 300.0;
  double min_fitness = 0.3;
  /// Goniometer: white noise on Theta (standard deviation), seeded.
  double angle_noise_std = 0.002;
  double integration_step_s = 0.001;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// The subject of seed 003's experiments, calibrated to model (14) at Theta = 0.7, 150 us:
/// "IFAC2000" (towards Theta = 0.3 the gain rises 5.5 times from a falling stiffness, so the
/// natural frequency halves) or "IFAC2000-steady" (the gain rises 5 times from the recruitment
/// and moment-angle curves with nearly steady time constants, as the paper assumes; docs/knee.md).
/// Throws naming the name otherwise.
KneeParameters knee_preset(const std::string& name);

}  // namespace fesctl::plants
