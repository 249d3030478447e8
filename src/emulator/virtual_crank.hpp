#pragma once
// A minimal stand-in for the rider on the emulated MOTOmed: one rotational degree of
// freedom driven by the stimulation the emulated stimulator actually delivers.
//
//   a' = (q - a) / tau_a                 activation from the delivered charge rate q (uC/s)
//   J w' = k_q a - (b + c g) w - M_f     + motor torque in passive mode
//   phi' = w
//
// with g the MOTOmed gear (resistance). In passive mode a proportional motor controller
// holds the set speed. The numbers are chosen so that ~40 mA x 300 us on two channels at
// 20 Hz pedals at roughly 50 rpm in gear 0 (a plausible, not identified, rider).
#include <cstdint>

namespace fesctl::emulator {

struct VirtualCrankParameters {
  double inertia_kg_m2 = 0.5;
  double activation_time_constant_s = 0.15;
  double torque_per_charge_rate = 0.01;  ///< N m per (uC/s) of delivered charge
  double damping_Nm_s = 0.8;             ///< viscous load, N m per rad/s
  double gear_damping_Nm_s = 0.08;       ///< added per gear step
  double friction_Nm = 0.3;
  double motor_gain_Nm_s = 40.0;         ///< passive-mode speed controller
  double motor_max_Nm = 30.0;
};

class VirtualCrank {
 public:
  explicit VirtualCrank(VirtualCrankParameters p = {}) : p_(p) {}
  /// Adds a delivered pulse (mA, us) to the charge accumulated in the current step.
  void deliver_pulse(double current_mA, double pulse_width_us) noexcept;
  /// Integrates dt_s (semi-implicit Euler, sub-stepped at 1 ms).
  void step(double dt_s) noexcept;
  void set_gear(int gear) noexcept { gear_ = gear; }
  /// Passive mode: the motor drives the crank at speed_rpm (signed, + forward).
  void set_passive(bool passive, double speed_rpm) noexcept;
  double angle_deg() const noexcept;   ///< left crank from 12 o'clock, 0..360
  double speed_rpm() const noexcept;
  /// Torque as the MOTOmed reports it: + the rider drives, - the motor drives (N m).
  double torque_Nm() const noexcept { return reported_torque_Nm_; }
  double total_charge_uC() const noexcept { return total_charge_uC_; }

 private:
  VirtualCrankParameters p_;
  double phi_rad_ = 0.0;
  double omega_rad_s_ = 0.0;
  double activation_ = 0.0;
  double pending_charge_uC_ = 0.0;
  double total_charge_uC_ = 0.0;
  double reported_torque_Nm_ = 0.0;
  int gear_ = 0;
  bool passive_ = false;
  double passive_speed_rpm_ = 0.0;
};

}  // namespace fesctl::emulator
