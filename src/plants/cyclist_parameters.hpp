#pragma once
// Parameters of the virtual FES cyclist: a paraplegic rider on a recumbent trike mounted
// on an isotonic cycle trainer (Schauer thesis §4.4, seed 000 §2). The model equations are in
// virtual_cyclist.hpp; docs/cycling-model.md says where every number comes from.
#include <cstdint>
#include <string>
#include <vector>

#include "fesctl/config/option.hpp"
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
  /// Throws fesctl::InputError naming the muscle, field, value and bound.
  void validate() const;

  /// One [[muscle]] of a subject file (config/option.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(name).required().doc("e.g. \"right_quadriceps\"; names the group and side unless given"));
    a->Visit(FESCTL_NVP(group).one_of(FESCTL_MUSCLE_GROUP_NAMES).default_from(
        [this] { return stim::muscle_group_named(name); }, "from the name"));
    a->Visit(FESCTL_NVP(side).one_of(FESCTL_SIDE_NAMES).default_from([this] { return stim::side_named(name); },
                                                                     "from the name"));
    a->Visit(FESCTL_NVP(channel).at_least(0).at_most(stim::kMaxStimChannels - 1).default_from(
        [a] { return static_cast<int>(a->array_index()); }, "position in the list"));
    a->Visit(FESCTL_NVP(max_torque_Nm)
                 .at_most(1000)
                 .at_least(0)
                 .in_unit("N m")
                 .doc("isometric joint torque, full recruitment"));
    a->Visit(FESCTL_NVP(threshold_charge_nC)
                 .at_most(1e6)
                 .at_least(0)
                 .in_unit("nC")
                 .doc("recruitment starts (current x pulse width)"));
    a->Visit(FESCTL_NVP(saturation_charge_nC)
                 .at_most(1e6)
                 .above(0)
                 .in_unit("nC")
                 .doc("full recruitment (> threshold)"));
    a->Visit(FESCTL_NVP(contraction_delay_s).at_least(0).at_most(1).in_unit("s").doc("t1, Fig. 4.14"));
    a->Visit(FESCTL_NVP(activation_time_constant_s).at_most(3600).above(0).in_unit("s").doc("t2, Fig. 4.14"));
    a->Visit(FESCTL_NVP(relaxation_delay_s).at_least(0).at_most(1).in_unit("s").doc("t3, Fig. 4.14"));
    a->Visit(FESCTL_NVP(relaxation_time_constant_s).at_most(3600).above(0).in_unit("s").doc("t4, Fig. 4.14"));
    a->Visit(FESCTL_NVP(fatigue_time_constant_s)
                 .at_most(1e9)
                 .above(0)
                 .in_unit("s")
                 .doc("1e9: practically no fatigue"));
    a->Visit(FESCTL_NVP(recovery_time_constant_s).at_most(3600).above(0).in_unit("s"));
    a->Visit(FESCTL_NVP(min_fitness).at_least(0).at_most(1).doc("fitness never falls below this"));
    a->Visit(
        FESCTL_NVP(coactivation_ratio)
            .at_most(100)
            .at_least(0)
            .default_from([this, d = coactivation_ratio] { return group == MuscleGroup::gluteus ? 0.0 : d; },
                          "0.3 (gluteus: 0)")
            .doc("hip moment / knee moment of a bi-articular muscle (Fig. 4.7)"));
    a->Visit(FESCTL_NVP(max_shortening_velocity_rad_s)
                 .at_most(100)
                 .above(0)
                 .in_unit("rad/s")
                 .doc("force-velocity v_max"));
    a->Visit(FESCTL_NVP(max_lengthening_factor)
                 .at_most(100)
                 .at_least(1)
                 .doc("force factor limit when lengthening"));
  }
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

  /// The keys of a subject file (config/option.hpp), grouped in tables as in
  /// examples/subjects/S1.toml.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(name));
    a->Visit(FESCTL_NVP(description));
    a->Visit(FESCTL_NVP(geometry).doc("five-bar linkage, Schauer thesis (4.1)-(4.3), Table 4.2"));
    a->Table("legs", "both legs alike", [&](auto& t) {
      t.Visit(FESCTL_NVP(thigh_mass_kg).at_most(50).at_least(0).in_unit("kg"));
      t.Visit(
          FESCTL_NVP(shank_mass_kg).at_most(50).at_least(0).in_unit("kg").doc("shank, foot and orthosis"));
      t.Visit(FESCTL_NVP(thigh_com_fraction).at_least(0).at_most(1).doc("centre of mass from the hip / thigh length"));
      t.Visit(FESCTL_NVP(shank_com_fraction).at_least(0).at_most(1).doc("centre of mass from the knee / shank length"));
      t.Visit(FESCTL_NVP(thigh_gyration_fraction).at_least(0).at_most(1).doc("radius of gyration / length"));
      t.Visit(FESCTL_NVP(shank_gyration_fraction).at_least(0).at_most(1));
    });
    a->Table("trainer", "crank, chain, flywheel and brake, referred to the crank", [&](auto& t) {
      t.Visit(FESCTL_NVP(crank_inertia_kgm2).at_most(100).above(0).in_unit("kg m^2"));
      t.Visit(FESCTL_NVP(static_friction_Nm).at_most(1000).at_least(0).in_unit("N m"));
      t.Visit(FESCTL_NVP(static_friction_smoothing_rad_s).at_most(100).above(0).in_unit("rad/s"));
      t.Visit(FESCTL_NVP(viscous_friction_Nms).at_most(100).at_least(0).in_unit("N m s"));
      t.Visit(FESCTL_NVP(nominal_resistance_Nms)
                  .at_most(100)
                  .at_least(0)
                  .in_unit("N m s")
                  .doc("brake torque per crank speed"));
    });
    a->Table("noise", "unmodelled torque, Ornstein-Uhlenbeck", [&](auto& t) {
      t.Visit(FESCTL_NVP(torque_noise_Nm).at_most(1000).at_least(0).in_unit("N m").doc("standard deviation"));
      t.Visit(FESCTL_NVP(torque_noise_time_constant_s).at_most(3600).above(0).in_unit("s"));
    });
    a->Table("sensor", "absolute encoder, cadence by differentiation and low-pass", [&](auto& t) {
      t.Visit(FESCTL_NVP(encoder_bits).at_least(4).at_most(24));
      t.Visit(FESCTL_NVP(sensor_period_s).at_most(3600).above(0).in_unit("s"));
      t.Visit(
          FESCTL_NVP(cadence_window_s).at_most(3600).above(0).in_unit("s").doc("at most 64 sensor periods"));
      t.Visit(FESCTL_NVP(cadence_filter_time_constant_s).at_most(3600).at_least(0).in_unit("s"));
    });
    a->Table("simulation", "", [&](auto& t) {
      t.Visit(FESCTL_NVP(integration_step_s).above(0).at_most(0.01).in_unit("s").doc("<= sensor_period_s"));
      t.Visit(FESCTL_NVP(pulse_hold_s)
                  .at_most(3600)
                  .above(0)
                  .in_unit("s")
                  .doc("one pulse excites its muscle this long"));
    });
    a->Visit(config::option("muscle", &muscles).doc("one per stimulated muscle group"));
  }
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

  /// A subject file: the cyclist's keys, nominal_pulse_width_us and the [pattern] table.
  template <class Archive>
  void Serialize(Archive* a) {
    cyclist.Serialize(a);
    a->Visit(FESCTL_NVP(nominal_pulse_width_us)
                 .at_most(1000)
                 .above(0)
                 .in_unit("us")
                 .doc("pulse width the PRBS test was tuned around"));
    a->Visit(config::option("pattern", &pattern).doc("the stimulation pattern (pattern file keys)"));
  }
};
VirtualSubject subject_preset(const std::string& name);

}  // namespace fesctl::plants
