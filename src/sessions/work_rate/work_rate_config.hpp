#pragma once
// The session file of isokinetic work-rate control (thesis §6.4) and the isotonic comparison
// (§6.2), read with strict validation before anything moves: an unknown key or an impossible
// value is rejected naming the key. Keys are declared once, in the Serialize members.
//
// Defaults are the thesis' experiment: 40 rpm held by the customised motor cadence controller
// (§5.7, examples/design/motor_cadence_repetitive.toml), quadriceps and hamstrings stimulated
// (Table 5.6); Test P one minute passive; Test T a pulse-width staircase; Test WRT steps
// 0 <-> 10.2 W, t_r^{A_r} = 6 and t_r^{A_o} = 4 revolutions, lambda = 0.95 (Fig. 6.7),
// compared with lambda = 0.98 (the advised 0.98 <= lambda < 1).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/runtime/step_schedule.hpp"

namespace fesctl::sessions {

struct WorkRateTestP {
  double duration_s = 60.0;  ///< thesis: one minute
  double settle_s = 5.0;     ///< not tabulated (the motor loop settles)
  int lut_bins = 36;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(duration_s).at_least(10).at_most(600).in_unit("s").doc("passive cycling (thesis: 60 s)"));
    a->Visit(FESCTL_NVP(settle_s).at_least(0).at_most(60).in_unit("s").doc("left out of the table"));
    a->Visit(FESCTL_NVP(lut_bins).at_least(4).at_most(360).doc("bins of the passive-torque table (5.28)"));
  }
};

struct WorkRateTestT {
  double start_us = 60.0;  ///< first pulse width of the staircase
  double step_us = 10.0;
  double max_us = 300.0;
  int revolutions_per_step = 4;  ///< each step held this many crank revolutions
  double rise_torque_Nm = 0.3;   ///< the static curve above this is the risen part

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(start_us).at_least(0).at_most(1000).in_unit("us").doc("first pulse width"));
    a->Visit(FESCTL_NVP(step_us).above(0).at_most(100).in_unit("us").doc("staircase step"));
    a->Visit(FESCTL_NVP(max_us).above(0).at_most(1000).in_unit("us").doc("last pulse width (static curve)"));
    a->Visit(FESCTL_NVP(revolutions_per_step).at_least(2).at_most(50).doc("revolutions per step"));
    a->Visit(FESCTL_NVP(rise_torque_Nm)
                 .above(0)
                 .at_most(5)
                 .in_unit("N m")
                 .doc("revolution-averaged torque above which the torque has risen"));
  }
};

struct WorkRateTestWrt {
  double duration_s = 300.0;
  double work_rate_W = 10.2;  ///< the upper level of the steps (thesis Fig. 6.7)
  std::vector<double> step_times_s{15.0, 60.0, 90.0, 135.0, 165.0};  ///< alternating 0 -> W -> 0 ...
  double reference_rise_revolutions = 6.0;
  double observer_rise_revolutions = 4.0;
  std::vector<double> forgetting_factors{0.95, 0.98};  ///< the first is test_wrt, the rest compared
  double initial_gain_Nm_per_us = 0.05;
  double initial_covariance = 1e-3;
  double max_covariance = 1e-2;
  double min_gain_Nm_per_us = 1e-4;
  int min_updates = 3;
  bool stimulation_off_at_zero_W = true;  ///< W_r = 0: u = 0, the motor alone turns the legs
  double off_torque_Nm = 0.25;  ///< ... once b^ (u - u_thr) is below this (the estimate's scatter: 0.3 N m)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(duration_s).at_least(30).at_most(3600).in_unit("s").doc("length of Test WRT"));
    a->Visit(FESCTL_NVP(work_rate_W).above(0).at_most(100).in_unit("W").doc("upper level of the steps"));
    a->Visit(FESCTL_NVP(step_times_s)
                 .at_least(0)
                 .at_most(3600)
                 .at_most_items(100)
                 .in_unit("s")
                 .doc("the reference alternates 0 W -> work_rate_W -> 0 W at these times"));
    a->Visit(FESCTL_NVP(reference_rise_revolutions).at_least(0).at_most(100).doc("t_r^{A_r} in revolutions"));
    a->Visit(FESCTL_NVP(observer_rise_revolutions).at_least(0).at_most(100).doc("t_r^{A_o} in revolutions"));
    a->Visit(FESCTL_NVP(forgetting_factors)
                 .above(0)
                 .at_most(1)
                 .at_most_items(10)
                 .doc("lambda of each run; the first is reported as test_wrt"));
    a->Visit(FESCTL_NVP(initial_gain_Nm_per_us).above(0).at_most(10).in_unit("N m/us").doc("b^(0)"));
    a->Visit(FESCTL_NVP(initial_covariance).above(0).at_most(10).doc("P(0)"));
    a->Visit(FESCTL_NVP(max_covariance)
                 .above(0)
                 .at_most(100)
                 .doc("P is held at most here (no excitation at u_thr)"));
    a->Visit(FESCTL_NVP(min_gain_Nm_per_us)
                 .above(0)
                 .at_most(1)
                 .in_unit("N m/us")
                 .doc("b^ at or below: the last design is kept"));
    a->Visit(FESCTL_NVP(min_updates)
                 .at_least(0)
                 .at_most(100)
                 .doc("excited revolutions before the first redesign"));
    a->Visit(
        FESCTL_NVP(stimulation_off_at_zero_W)
            .doc("W_r = 0 switches the stimulation off (false: the pulse width stays at the threshold)"));
    a->Visit(
        FESCTL_NVP(off_torque_Nm)
            .at_least(0)
            .at_most(5)
            .in_unit("N m")
            .doc("at W_r = 0 the stimulation goes off once the model's torque b^ (u - u_thr) is below this"));
  }
};

struct WorkRateIsotonic {
  bool run = true;
  double duration_s = 60.0;
  double work_rate_W = 10.2;    ///< the resistance m_R = W / omega_r for the first half, then 0 W
  double lower_limit_Nm = 0.0;  ///< the smallest resistance of the device (unbraked)
  /// The FES cadence LQG (§6.3); its plant is the trike model M1 (at 2002), S̄_d is set to
  /// the cadence frequency of omega_r. Relative to this file's folder.
  std::string cadence_design_file = "design/m1_cadence_lqg.toml";
  double initial_pulse_width_us = 250.0;  ///< the controller starts here (bumpless)
  double base_cadence_rpm = 10.0;         ///< below omega_r: the motor only brakes (§5.6.2)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(run).doc("run the isotonic comparison (§6.2)"));
    a->Visit(
        FESCTL_NVP(duration_s).at_least(20).at_most(600).in_unit("s").doc("first half W, second half 0 W"));
    a->Visit(
        FESCTL_NVP(work_rate_W).at_least(0).at_most(100).in_unit("W").doc("desired power of the first half"));
    a->Visit(FESCTL_NVP(lower_limit_Nm).at_least(0).at_most(10).in_unit("N m").doc("smallest resistance"));
    a->Visit(
        FESCTL_NVP(cadence_design_file).doc("FES cadence LQG design (§6.3); relative to this file's folder"));
    a->Visit(FESCTL_NVP(initial_pulse_width_us)
                 .above(0)
                 .at_most(1000)
                 .in_unit("us")
                 .doc("start of the cadence loop"));
    a->Visit(FESCTL_NVP(base_cadence_rpm)
                 .at_least(0)
                 .at_most(80)
                 .in_unit("rpm")
                 .doc("the device's base cadence (below cadence_rpm: it only brakes)"));
  }
};

struct WorkRateLoop {
  double tick_ms = 5.0;
  int controller_every_ticks = 4;
  int stimulation_every_ticks = 10;
  int onset_ramp_pulses = 2;
  double max_pulse_width_us = 500.0;  ///< u_max of the torque controller
  double max_cadence_rpm = 90.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(tick_ms).above(0).at_most(50).in_unit("ms").doc("loop tick = EKF step (§5.5.3: 5 ms)"));
    a->Visit(
        FESCTL_NVP(controller_every_ticks).at_least(1).at_most(100).doc("motor controller every n ticks"));
    a->Visit(
        FESCTL_NVP(stimulation_every_ticks).at_least(1).at_most(200).doc("pulses every n ticks (10: 20 Hz)"));
    a->Visit(
        FESCTL_NVP(onset_ramp_pulses).at_least(0).at_most(20).doc("pulse-width ramp at each onset (§5.5.2)"));
    a->Visit(FESCTL_NVP(max_pulse_width_us).above(0).at_most(1000).in_unit("us").doc("u_max"));
    a->Visit(FESCTL_NVP(max_cadence_rpm).above(0).at_most(200).in_unit("rpm").doc("supervision limit"));
  }
};

struct WorkRateConfig {
  std::string subject = "S1";
  std::uint64_t seed = 1;
  double cadence_rpm = 40.0;  ///< omega_r
  /// The motor cadence design problem (§5.7, its plant (5.34)); relative to this file's folder.
  std::string motor_design_file = "design/motor_cadence_repetitive.toml";
  WorkRateTestP test_p;
  WorkRateTestT test_t;
  WorkRateTestWrt test_wrt;
  WorkRateIsotonic isotonic;
  WorkRateLoop loop;
  std::string source_dir = ".";  ///< not a key

  double controller_Ts_s() const { return 1e-3 * loop.tick_ms * loop.controller_every_ticks; }
  double revolution_s() const { return 60.0 / cadence_rpm; }  ///< T_s^omega = 1/omega_r, omega_r in rev/s
  std::string motor_design_path() const;
  std::string cadence_design_path() const;
  /// The reference W_r(t) of Test WRT.
  runtime::StepSchedule work_rate_reference() const;
  void validate() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(subject).doc("virtual rider on the virtual motorised ergometer (S1, S2)"));
    a->Visit(
        FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc("seeds the rider's noise; same seed, same numbers"));
    a->Visit(
        FESCTL_NVP(cadence_rpm).at_least(10).at_most(80).in_unit("rpm").doc("omega_r, held by the motor"));
    a->Visit(
        FESCTL_NVP(motor_design_file).doc("motor cadence design (§5.7); relative to this file's folder"));
    a->Visit(FESCTL_NVP(test_p).doc("Test P: passive cycling, the passive-torque table"));
    a->Visit(FESCTL_NVP(test_t).doc("Test T: pulse-width staircase, threshold and static curve"));
    a->Visit(FESCTL_NVP(test_wrt).doc("Test WRT: work-rate steps under self-tuning control"));
    a->Visit(FESCTL_NVP(isotonic).doc("isotonic work rate (§6.2): resistance from power and cadence"));
    a->Visit(FESCTL_NVP(loop).doc("the 5 ms loop of §5.5.3"));
  }
};

WorkRateConfig parse_work_rate_config(const std::string& toml_text, const std::string& source_name);
WorkRateConfig load_work_rate_config(const std::string& path);
nlohmann::json work_rate_config_to_json(const WorkRateConfig& config);

}  // namespace fesctl::sessions
