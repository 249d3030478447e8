#pragma once
// The virtual motorised ergometer: a THERA-vital-like trainer as the thesis §5.3 describes
// it, whose crank is driven by the rider of plants/virtual_cyclist.hpp (the same legs and
// stimulated muscles) or, without a rider, carries only the calibration weight of §5.4.1.
//
// DC drive at the crank (gear included), thesis (5.1)-(5.3):
//   L di/dt = u_a - i R - k_v omega,   m_M = k_m i,   u_a = gamma U   (PWM duty cycle gamma)
// discretised exactly over the control step with u_a and omega held.
// Built-in cascade (Fig. 5.4), run every control_step_s:
//   omega_T = (u_a - i R^) / k^_v                                  IR compensation (5.4)
//   m_C     = PI(omega_r_T - omega_T) limited to [m_lower, m_upper]  speed loop
//   m_MoI   = -J_e d omega_T / dt   (filtered derivative, J_e = moi_inertia_kgm2 / moi)
//   m_FC    = M^_s sign(omega_T)                                    static compensation
//   inner loop: PI on the current towards (m_C + m_MoI + m_FC) / k_m, output gamma
// Because R^ != R the sensed cadence carries the load-dependent bias
//   omega_T = (k_v omega + i (R - R^) + L di/dt) / k^_v,
// which is why the EKF estimates k_omega = omega / omega_T (5.5).
// PWM mode: the cascade is off and gamma is the duty-cycle command, applied after
// duty_cycle_latency_s (the serial link's share of (5.34)'s three-sample delay). Around an
// operating point the linear core is first order: static gain U / (100 k_v) rad/s per %
// (defaults: 0.0621 rad/s = 0.593 rpm per %, (5.34)'s coefficients; the thesis prints 1.16)
// and time constant J R / (k_m k_v) with J the crank's and the legs' inertia (44.6 ms with
// the defaults and S1: seen through omega_T, whose I R term passes part of the duty cycle at
// once, the identification finds (5.34)'s 0.458 pole; crank_inertia_kgm2); checked by the
// motor-cadence session's identification from omega_T.
//
// Crank: J dw/dt = m_M + m_L + M_s sign(w) + k_f w (+ the rider's leg dynamics and muscle
// torques when a rider sits on it), (5.7); M_s < 0 and k_f <= 0 oppose motion, and m_L is
// the calibration weight's moment (5.9), -m g l_c cos(phi). sign(w) is exact while the
// crank moves (so that the calibration's (5.7) can recover M_s and k_f); the bare crank
// sticks at rest (Karnopp), with a rider sign(w) is linear within friction_band_rad_s.
//
// What the device reports (Tables 5.1-5.3):
//   every serial_period_s: cadence raw = round(omega_T / 0.5 rpm) and motor moment raw =
//     round((m_M - k_mb) / k_ma) (both signed char; so that (5.6) with the truth constants
//     is the exact inverse up to quantisation);
//   sector-change events of the six-sector disk, polled every sector_poll_period_s
//     (configuration 1; not in PWM mode, the firmware bug of §5.3);
//   an 8-bit absolute angle every angle_sensor_period_s (configuration 2).
// Set-points take the device's integer settings with the conversions of Table 5.2 and
// §5.4.1 (cad_r, lb_m, ub_m, gamma, moi, scm); out-of-range settings are clamped to the
// device's range.
//
// advance() and every command allocate and throw nothing; the constructor validates.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>

#include "fesctl/plants/virtual_cyclist.hpp"

namespace fesctl::plants {

/// The device's true constants, which the calibration of §5.4.1 has to recover. Defaults:
/// thesis Table 5.4 (customised-controller column) and the limit calibration of §5.4.1.
struct ErgometerTruth {
  double k_ma_Nm = 0.3389;          ///< (5.6) Nm per moment count
  double k_mb_Nm = -0.135;          ///< (5.6) offset
  double static_friction_Nm = -3.97;  ///< M_s of (5.7), negative: opposes motion
  double damping_Nms = -0.0001;     ///< k_f of (5.7), per rad/s
  double k_lower_a_Nm = -0.12;      ///< (5.13) m_lower = k_lower_a lb_m + k_lower_b
  double k_lower_b_Nm = -1.37;
  double k_upper_a_Nm = 0.15;       ///< (5.12) m_upper = k_upper_a ub_m (= factory)
  double cadence_reference_rpm_per_count = 0.75;  ///< Table 5.2: omega_r_T = 0.75 cad_r
};

struct ErgometerParameters {
  ErgometerTruth truth;
  // DC drive referred to the crank.
  /// U: 100 k_v 0.3217 / (1 - 0.4576) rpm/% = 12.42 V gives (5.34)'s own DC gain, 0.593
  /// rpm/% (the thesis prints 1.16; docs/ergometer-control.md), and 59 rpm at 100 %.
  double supply_V = 12.42;
  double armature_resistance_ohm = 0.17;
  double armature_inductance_H = 0.0005;
  double motor_constant_Nm_per_A = 2.0;       ///< k_m = k_v (SI)
  double resistance_estimate_ohm = 0.10;      ///< R^ of (5.4)
  double velocity_constant_estimate_Vs = 2.1;  ///< k^_v of (5.4)
  double max_moment_Nm = 15.0;
  /// Motor, gear and cranks without legs (no source gives it). Chosen so that Test PRBS of
  /// the motor-cadence session identifies (5.34) with the S1 rider on the crank: crank 0.95 +
  /// legs 0.10 (S1's mean over a turn, LegDynamicsTable) = 1.05 kg m^2 gives 0.317 q^-3 /
  /// (1 - 0.452 q^-1). J R / (k_m k_v) = 25.6 ms alone would ask for 0.60 kg m^2 in all, but
  /// the model is identified from omega_T (5.4), which passes 1 - R^/R = 41 % of the duty
  /// cycle at once (the armature current's I R term), so a fit through omega_T has a faster
  /// pole than the mechanics: 0.60 kg m^2 gave 0.374 (-18 %), 0.40 gave 0.372
  /// (docs/ergometer-control.md lists the sweep).
  double crank_inertia_kgm2 = 0.95;
  /// With a rider only: sign(w) of (5.7) is exact beyond this speed and linear inside it
  /// (the rider's explicit integrator; the bare crank has exact Karnopp stiction).
  double friction_band_rad_s = 0.01;
  // Built-in controller.
  double control_step_s = 0.001;
  double current_loop_time_constant_s = 0.004;
  double speed_gain_Nm_per_rpm = 2.0;
  double speed_integral_time_s = 0.25;
  double moi_inertia_kgm2 = 10.0;             ///< J_e = this / moi (moi = 50: 0.2 kg m^2)
  double moi_derivative_time_constant_s = 0.02;
  /// The device's smoothing of omega_T and m_M (no source; 10 ms would put a 0.554 pole
  /// rather than (5.34)'s 0.458 into the model identified from omega_T).
  double sensed_signal_time_constant_s = 0.002;
  double static_compensation_smoothing_rpm = 0.05;  ///< sign(omega_T) ~ omega_T / (|omega_T| + this)
  // Signals.
  double serial_period_s = 0.02;
  double sector_poll_period_s = 0.01;
  double angle_sensor_period_s = 0.005;
  double duty_cycle_latency_s = 0.04;
  std::array<double, 6> sector_sizes_deg{20.0, 40.0, 60.0, 80.0, 70.0, 90.0};
  double first_sector_border_deg = 0.0;
  bool first_sector_white = true;
  // Calibration weight and voluntary pedalling (§5.4.1).
  double crank_arm_length_m = 0.11;
  double pedalling_gain_Nm_per_rpm = 2.0;   ///< the investigator's PI on the true cadence
  double pedalling_integral_time_s = 0.5;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

enum class DriveMode : std::uint8_t {
  built_in = 0,    ///< cascade of Fig. 5.4 (measurement configuration 1)
  duty_cycle = 1,  ///< PWM duty cycle set directly (configuration 2)
};

struct ErgometerSerialSample {
  double t_s = 0.0;
  int cadence_raw = 0;  ///< signed char, 0.5 rpm per count (factory)
  int moment_raw = 0;   ///< signed char, (5.6)
  std::uint32_t sequence = 0;
};

struct SectorEvent {
  double t_s = 0.0;
  bool white = false;
};

class MotorisedErgometer {
 public:
  /// Without a rider the crank carries only the calibration weight (if any).
  explicit MotorisedErgometer(ErgometerParameters parameters, std::optional<VirtualCyclist> rider = {});

  // Set-points in the device's integer units (Table 5.2), clamped to the device range.
  void set_mode(DriveMode mode) noexcept;
  void set_cadence_reference(int cad_r) noexcept;  ///< -80..80
  void set_lower_limit(int lb_m) noexcept;          ///< 0..150
  void set_upper_limit(int ub_m) noexcept;          ///< 0..150
  void set_duty_cycle(int gamma_percent) noexcept;  ///< -100..100, applied after the latency
  void set_moment_of_inertia(int moi) noexcept;     ///< 1 (max) .. 250 (min)
  void set_static_compensation(int scm) noexcept;   ///< 0..150, M^_s = k_ma scm + k_mb (5.10)
  void set_calibration_weight_kg(double mass_kg) noexcept;
  /// An able-bodied investigator pedalling voluntarily at a constant cadence (the
  /// moment-limit staircases of §5.4.1): a PI torque on the true cadence, added at the
  /// crank. NaN switches it off.
  void set_pedalling_cadence_rpm(double cadence_rpm) noexcept;
  double pedalling_torque_Nm() const noexcept { return pedalling_torque_Nm_; }
  /// Places the crank at an angle and speed (with the controller primed there).
  void start(double angle_deg, double cadence_rpm) noexcept;

  /// Simulates dt_s ahead; the pulses go to the rider's muscles at the start.
  void advance(double dt_s, std::span<const ChannelPulse> pulses = {}) noexcept;

  // What the device reports.
  const ErgometerSerialSample& last_serial_sample() const noexcept { return serial_; }
  /// Pops the oldest pending sector-change event; false when none.
  bool pop_sector_event(SectorEvent& event) noexcept;
  std::uint8_t absolute_angle_count() const noexcept { return angle_count_; }
  double absolute_angle_deg() const noexcept { return angle_count_ * (360.0 / 256.0); }

  // Truth (for tests and evaluation).
  double time_s() const noexcept { return time_s_; }
  double true_angle_deg() const noexcept;
  double true_cadence_rpm() const noexcept;
  double motor_moment_Nm() const noexcept { return motor_moment_Nm_; }
  double sensed_cadence_rpm() const noexcept { return sensed_cadence_rpm_; }  ///< omega_T
  double load_moment_Nm() const noexcept { return load_moment_Nm_; }          ///< m_L (5.9)
  double rider_active_torque_Nm() const noexcept { return rider_ ? rider_->active_torque_Nm() : 0.0; }
  double lower_limit_Nm() const noexcept { return lower_Nm_; }
  double upper_limit_Nm() const noexcept { return upper_Nm_; }
  double static_compensation_Nm() const noexcept { return static_comp_Nm_; }
  double cadence_reference_T_rpm() const noexcept { return reference_T_rpm_; }
  bool has_rider() const noexcept { return rider_.has_value(); }
  const VirtualCyclist* rider() const noexcept { return rider_ ? &*rider_ : nullptr; }
  const ErgometerParameters& parameters() const noexcept { return p_; }

 private:
  void control_step(double h, std::span<const ChannelPulse> pulses) noexcept;
  double angle_rad() const noexcept;
  double cadence_rad_s() const noexcept;
  bool white_at(double angle_deg) const noexcept;
  void sample_signals() noexcept;

  ErgometerParameters p_;
  std::optional<VirtualCyclist> rider_;
  // Crank without a rider.
  double theta_rad_ = 0.0;
  double omega_rad_s_ = 0.0;
  double weight_kg_ = 0.0;
  double pedalling_rpm_ = std::numeric_limits<double>::quiet_NaN();
  double pedalling_integral_Nm_ = 0.0;
  double pedalling_torque_Nm_ = 0.0;
  // Drive state.
  DriveMode mode_ = DriveMode::built_in;
  double current_A_ = 0.0;
  double duty_ = 0.0;
  double current_integral_V_ = 0.0;
  double speed_integral_Nm_ = 0.0;
  double sensed_cadence_rpm_ = 0.0;
  double sensed_moment_Nm_ = 0.0;
  double moi_filter_rpm_ = 0.0;
  double motor_moment_Nm_ = 0.0;
  double load_moment_Nm_ = 0.0;
  // Settings.
  double reference_T_rpm_ = 0.0;
  double lower_Nm_ = 0.0;
  double upper_Nm_ = 0.0;
  double moi_inertia_kgm2_ = 0.0;
  double static_comp_Nm_ = 0.0;
  static constexpr int kDutyQueue = 64;
  std::array<std::pair<double, double>, kDutyQueue> duty_queue_{};  ///< (apply at, duty)
  int duty_head_ = 0, duty_size_ = 0;
  double duty_command_ = 0.0;
  // Signals.
  double time_s_ = 0.0;
  double next_serial_s_ = 0.0;
  double next_poll_s_ = 0.0;
  double next_angle_s_ = 0.0;
  ErgometerSerialSample serial_{};
  bool last_white_ = false;
  static constexpr int kEventQueue = 64;
  std::array<SectorEvent, kEventQueue> events_{};
  int event_head_ = 0, event_size_ = 0;
  std::uint8_t angle_count_ = 0;
};

}  // namespace fesctl::plants
