#pragma once
// Parameters of the virtual FES cyclist: a paraplegic rider on a recumbent trike mounted
// on an isotonic cycle trainer (Schauer thesis §4.4, seed 000 §2). The model equations are in
// virtual_cyclist.hpp; docs/cycling-model.md says where every number comes from.
#include <cstdint>
#include <string>
#include <vector>

#include "fesctl/stim/rider_geometry.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::plants {

using stim::MuscleGroup;
using stim::Side;

/// One stimulated muscle group.
struct MuscleParameters {
  std::string name;                       ///< e.g. "right_quadriceps"
  MuscleGroup group = MuscleGroup::quadriceps;
  Side side = Side::right;
  int channel = 0;                        ///< stimulator channel that reaches this muscle
  double max_torque_Nm = 30.0;            ///< isometric joint torque, full recruitment, fresh
  /// Recruitment over the charge q = current * pulse width (mA * us = nC): 0 below the
  /// threshold, linear up to saturation, 1 above.
  double threshold_charge_nC = 6000.0;
  double saturation_charge_nC = 40000.0;
  /// Fig. 4.14: contraction delay t1, activation time constant (t2), relaxation delay t3,
  /// relaxation time constant (t4).
  double contraction_delay_s = 0.04;
  double activation_time_constant_s = 0.05;
  double relaxation_delay_s = 0.04;
  double relaxation_time_constant_s = 0.10;
  /// Fatigue/recovery of the fitness f in [min_fitness, 1] (Riener-type first order).
  double fatigue_time_constant_s = 600.0;
  double recovery_time_constant_s = 300.0;
  double min_fitness = 0.3;
  /// Unwanted hip moment of the bi-articular quadriceps (hip flexion) and hamstrings (hip
  /// extension), Fig. 4.7, as a fraction of the knee moment.
  double coactivation_ratio = 0.3;
  /// Force-velocity: force factor 1 - v / v_max for joint shortening velocity v (rad/s),
  /// limited to [0, max_lengthening_factor].
  double max_shortening_velocity_rad_s = 8.0;
  double max_lengthening_factor = 1.3;
  void validate() const;
};

struct CyclistParameters {
  std::string name = "custom";
  std::string description;
  stim::RiderGeometry geometry;           ///< five-bar linkage (4.1)-(4.3)
  // Leg segments (both legs alike): thigh; shank with foot and ankle orthosis.
  double thigh_mass_kg = 6.5;
  double shank_mass_kg = 4.5;
  double thigh_com_fraction = 0.43;       ///< centre of mass from the hip / thigh length
  double shank_com_fraction = 0.55;       ///< centre of mass from the knee / shank length
  double thigh_gyration_fraction = 0.32;  ///< radius of gyration about the CoM / length
  double shank_gyration_fraction = 0.30;
  /// Crank, chain, drive wheel and trainer flywheel, referred to the crank axis.
  double crank_inertia_kgm2 = 2.0;
  double static_friction_Nm = 0.5;
  double static_friction_smoothing_rad_s = 0.05;  ///< tau_c omega / (|omega| + this)
  double viscous_friction_Nms = 0.05;
  /// Trainer brake: torque = resistance * omega (N m per rad/s at the crank).
  double nominal_resistance_Nms = 0.4;
  /// Unmodelled torque: Ornstein-Uhlenbeck noise, standard deviation and time constant.
  double torque_noise_Nm = 0.3;
  double torque_noise_time_constant_s = 0.2;
  /// One pulse keeps its muscle excited for this long (the stimulation period, 20 Hz).
  double pulse_hold_s = 0.05;
  // Crank sensor: absolute encoder, cadence by differentiation and low-pass filtering.
  int encoder_bits = 10;
  double sensor_period_s = 0.01;
  double cadence_window_s = 0.05;
  double cadence_filter_time_constant_s = 0.04;
  double integration_step_s = 0.001;
  std::vector<MuscleParameters> muscles;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// Parameters of a preset subject: "S1" or "S2" (throws naming the name otherwise).
CyclistParameters cyclist_preset(const std::string& name);
/// Names of the built-in presets.
std::vector<std::string> cyclist_preset_names();

/// A virtual subject: the rider-trike-trainer model and the stimulation pattern set up for
/// this rider (its channels, intervals, currents and latencies).
struct VirtualSubject {
  CyclistParameters cyclist;
  stim::PatternSettings pattern;
  /// The pulse width around which the subject's PRBS test was tuned (us).
  double nominal_pulse_width_us = 300.0;
};
VirtualSubject subject_preset(const std::string& name);

}  // namespace fesctl::plants
