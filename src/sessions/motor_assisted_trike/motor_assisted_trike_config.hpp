#pragma once
// The session file of motor-assisted FES cycling on the virtual trike (thesis §4.4.2,
// Figs. 4.9 and 4.11), read with strict validation before anything moves: an unknown key or
// an impossible value is rejected naming the key. Keys are declared once, in the Serialize
// members.
//
// Defaults: subject S1 on trike I with the trainer at its nominal resistance, 40 rpm held by
// the auxiliary motor; a throttle phase (the pulse width set by hand, Fig. 4.9) and a power
// phase (the rider's power under feedback, Fig. 4.11) with steps 0 -> 8 -> 14 -> 4 -> 0 W and
// a load step (the trainer's resistance x 1.5) that the motor alone has to absorb.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/runtime/step_schedule.hpp"

namespace fesctl::sessions {

struct TrikeMotorSettings {
  double inertia_kgm2 = 2.4;  ///< design model: crank 2.1 kg m^2 plus the legs (S1)
  double damping_Nms = 0.45;  ///< design model: viscous friction 0.05 + trainer 0.4 N m s (S1)
  double cadence_rise_time_s = 0.3;
  double min_torque_Nm = -15.0;
  double max_torque_Nm = 25.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(inertia_kgm2).above(0).at_most(50).in_unit("kg m^2").doc("J of the design model"));
    a->Visit(FESCTL_NVP(damping_Nms).above(0).at_most(20).in_unit("N m s").doc("d of the design model"));
    a->Visit(FESCTL_NVP(cadence_rise_time_s)
                 .above(0)
                 .at_most(10)
                 .in_unit("s")
                 .doc("rise time of the motor cadence loop (double pole)"));
    a->Visit(
        FESCTL_NVP(min_torque_Nm).at_least(-100).at_most(0).in_unit("N m").doc("largest braking torque"));
    a->Visit(FESCTL_NVP(max_torque_Nm).above(0).at_most(100).in_unit("N m").doc("largest driving torque"));
  }
};

struct TrikeThrottlePhase {
  bool run = true;
  double duration_s = 45.0;
  std::vector<double> pulse_width_us{200.0, 300.0, 250.0};  ///< the throttle's settings, equal parts

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(run).doc("run the throttle phase (Fig. 4.9: the pulse width set by hand)"));
    a->Visit(FESCTL_NVP(duration_s).at_least(10).at_most(3600).in_unit("s").doc("length of the phase"));
    a->Visit(FESCTL_NVP(pulse_width_us)
                 .at_least(0)
                 .at_most(1000)
                 .at_most_items(100)
                 .in_unit("us")
                 .doc("throttle settings, each held for an equal part of the phase"));
  }
};

struct TrikePowerPhase {
  double duration_s = 270.0;
  std::vector<double> step_times_s{10.0, 70.0, 130.0, 220.0};
  std::vector<double> levels_W{8.0, 14.0, 4.0, 0.0};  ///< W_r from each step time on (0 W before)
  double load_step_s = 175.0;                         ///< the trainer's resistance changes here (0: never)
  double load_factor = 1.5;                           ///< x the nominal resistance from load_step_s on
  double settle_revolutions = 12.0;                   ///< left out of the tracking error after each step
  /// u_thr and b^(0) from the throttle phase's static curve (the straight line (6.6) through
  /// its settings, as Test T) when it ran and the fit is usable; else threshold_us and
  /// initial_gain_Nm_per_us below
  bool from_throttle = true;
  double threshold_us = 140.0;  ///< u_thr (Test T of docs/work-rate.md for S1: 140 us)
  double reference_rise_revolutions = 6.0;
  double observer_rise_revolutions = 4.0;
  double forgetting_factor = 0.98;
  double initial_gain_Nm_per_us = 0.05;
  double initial_covariance = 1e-3;
  double max_covariance = 1e-2;
  double min_gain_Nm_per_us = 1e-4;
  int min_updates = 3;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(duration_s).at_least(30).at_most(3600).in_unit("s").doc("length of the power phase"));
    a->Visit(FESCTL_NVP(step_times_s)
                 .at_least(0)
                 .at_most(3600)
                 .at_most_items(100)
                 .in_unit("s")
                 .doc("times of the rider power reference's steps"));
    a->Visit(FESCTL_NVP(levels_W).at_least(0).at_most(200).at_most_items(100).in_unit("W").doc(
        "W_r from each step time on (as many as step_times_s), 0 W before"));
    a->Visit(FESCTL_NVP(load_step_s)
                 .at_least(0)
                 .at_most(3600)
                 .in_unit("s")
                 .doc("the trainer's resistance steps here (0: never)"));
    a->Visit(FESCTL_NVP(load_factor).at_least(0).at_most(5).doc("resistance x nominal from load_step_s on"));
    a->Visit(
        FESCTL_NVP(settle_revolutions).at_least(0).at_most(50).doc("left out of the errors after each step"));
    a->Visit(FESCTL_NVP(from_throttle).doc("u_thr and b^(0) from the throttle phase's static curve"));
    a->Visit(
        FESCTL_NVP(threshold_us).above(0).at_most(500).in_unit("us").doc("u_thr of the power loop (Test T)"));
    a->Visit(FESCTL_NVP(reference_rise_revolutions).at_least(0).at_most(100).doc("t_r^{A_r} in revolutions"));
    a->Visit(FESCTL_NVP(observer_rise_revolutions).at_least(0).at_most(100).doc("t_r^{A_o} in revolutions"));
    a->Visit(FESCTL_NVP(forgetting_factor).above(0.5).at_most(1).doc("lambda of the RLS (6.7)-(6.9)"));
    a->Visit(FESCTL_NVP(initial_gain_Nm_per_us).above(0).at_most(10).in_unit("N m/us").doc("b^(0)"));
    a->Visit(FESCTL_NVP(initial_covariance).above(0).at_most(10).doc("P(0)"));
    a->Visit(FESCTL_NVP(max_covariance).above(0).at_most(100).doc("P is held at most here"));
    a->Visit(FESCTL_NVP(min_gain_Nm_per_us)
                 .above(0)
                 .at_most(1)
                 .in_unit("N m/us")
                 .doc("b^ at or below: no redesign"));
    a->Visit(FESCTL_NVP(min_updates)
                 .at_least(0)
                 .at_most(100)
                 .doc("excited revolutions before the first redesign"));
  }
};

struct MotorAssistedTrikeConfig {
  std::string subject = "S1";
  std::uint64_t seed = 1;
  double cadence_rpm = 40.0;  ///< ω_r, held by the motor
  double max_pulse_width_us = 500.0;
  double max_cadence_rpm = 90.0;
  TrikeMotorSettings motor;
  TrikeThrottlePhase throttle;
  TrikePowerPhase power;

  static constexpr double Ts_s = 0.05;  ///< stimulation and motor-loop period (20 Hz, §4.4.2)
  double revolution_s() const { return 60.0 / cadence_rpm; }
  runtime::StepSchedule power_reference() const;
  runtime::StepSchedule throttle_schedule() const;
  runtime::StepSchedule resistance_factor() const;
  void validate() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(subject).doc("virtual rider on the virtual trike (S1, S2)"));
    a->Visit(
        FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc("seeds the rider's noise; same seed, same numbers"));
    a->Visit(FESCTL_NVP(cadence_rpm).at_least(10).at_most(80).in_unit("rpm").doc("ω_r, held by the motor"));
    a->Visit(FESCTL_NVP(max_pulse_width_us).above(0).at_most(1000).in_unit("us").doc("u_max (safety limit)"));
    a->Visit(
        FESCTL_NVP(max_cadence_rpm).above(0).at_most(200).in_unit("rpm").doc("overspeed (safety limit)"));
    a->Visit(FESCTL_NVP(motor).doc("the auxiliary motor's cadence loop"));
    a->Visit(FESCTL_NVP(throttle).doc("the throttle phase (Fig. 4.9)"));
    a->Visit(FESCTL_NVP(power).doc("the power phase (Fig. 4.11): the rider's power under feedback"));
  }
};

MotorAssistedTrikeConfig parse_motor_assisted_trike_config(const std::string& toml_text,
                                                           const std::string& source_name);
MotorAssistedTrikeConfig load_motor_assisted_trike_config(const std::string& path);
nlohmann::json motor_assisted_trike_config_to_json(const MotorAssistedTrikeConfig& config);
/// The key table of docs/motor-assisted-trike.md (its generated block).
std::string motor_assisted_trike_config_keys_markdown();

}  // namespace fesctl::sessions
