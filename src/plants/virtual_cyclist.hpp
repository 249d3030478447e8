#pragma once
// The virtual FES cyclist: rider + recumbent trike on an isotonic cycle trainer
// (Schauer thesis §4.4, Fig. 4.10; seed 000 §2). One degree of freedom, the crank angle
// theta (the five-bar linkage, thesis (4.1)-(4.3), fixes the legs), Lagrange's equation
//
//   M(theta) theta'' + 1/2 M'(theta) theta'^2 =
//       sum_i tau_i - V'(theta) - tau_c w/(|w| + eps) - (b + R) w + n(t) + tau_e,   w = theta'
//
//   M      = J_crank + M_leg(theta) + M_leg(theta + pi)   inertia referred to the crank
//   V      = V_leg(theta) + V_leg(theta + pi)              gravity of the legs: ripple at
//            twice the cadence (thesis §4.6.2, Fig. 4.17-4.18)
//   tau_c, eps, b   static (smoothed Coulomb) and viscous friction
//   R      trainer resistance (brake torque per rad/s), settable in steps
//   n      Ornstein-Uhlenbeck torque noise (seeded)
//   tau_e  external torque (a motor), held over advance()
//
// Muscle group i, stimulated on channel c_i, acts through its joint's moment arm
// (crank torque = joint torque * d joint angle / d crank angle, virtual work):
//
//   tau_i = T_i a_i f_i FV(v_i) arm_i(theta)
//   quadriceps: arm = dk + c dh (knee extension, unwanted hip flexion, Fig. 4.7)
//   hamstrings: arm = -dk - c dh (knee flexion, hip extension)
//   gluteus:    arm = -dh (hip extension)
//   v_i = arm_primary * w (joint shortening velocity), FV(v) = clamp(1 - v/v_max, 0, FV_max)
//
// Each pulse {I, pw} excites the muscle with the recruitment r = sat((I pw - q_thr) /
// (q_sat - q_thr)) for one stimulation period, seen after the contraction delay t1 and
// for a further max(t1, t3) after the period (t3 the relaxation delay; so a 20 Hz train
// stays fused and the force outlasts the train by t3, thesis Fig. 4.14); the
// activation follows first order,
//   a' = (u - a) / t_act  when u > a,   (u - a) / t_rel  otherwise,
// and the fitness fatigues while active and recovers while at rest,
//   f' = -(f - f_min) a / T_fat + (1 - f)(1 - a) / T_rec.
// Left/right asymmetry enters through the per-muscle strengths (the first harmonic of the
// ripple). The crank sensor is a 10-bit absolute encoder with cadence by differentiation
// and low-pass filtering (crank_encoder.hpp).
//
// Integration: fixed step h (1 ms) RK4 for (theta, w) with activations and excitations held
// over the step; activations exactly discretised, fitness explicit Euler, noise updated per
// sensor period. advance() allocates and throws nothing; a run with a given seed is
// reproducible.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fesctl/plants/crank_encoder.hpp"
#include "fesctl/plants/cyclist_parameters.hpp"
#include "fesctl/plants/leg_dynamics_table.hpp"
#include "fesctl/plants/seeded_random.hpp"
#include "fesctl/stim/pulse.hpp"

namespace fesctl::plants {

using stim::ChannelPulse;
using stim::kMaxStimChannels;

struct CyclistState {
  double time_s = 0.0;
  double crank_angle_rad = 0.0;   ///< unwrapped true angle
  double cadence_rad_s = 0.0;     ///< true angular velocity
};

class VirtualCyclist {
 public:
  /// Validates the parameters (throws std::invalid_argument); the rider starts at rest at
  /// crank angle 0 unless start() is called.
  explicit VirtualCyclist(CyclistParameters parameters, std::uint64_t seed = 1);
  /// Preset ("S1", "S2") by name.
  static VirtualCyclist preset(const std::string& name, std::uint64_t seed = 1);

  /// Put the crank at angle/cadence (as if cycling there; e.g. motor-assisted start);
  /// activations stay, the cadence filter is primed.
  void start(double crank_angle_rad, double cadence_rpm) noexcept;

  /// Apply `pulses` now (index = stimulator channel; a pulse fires when current and pulse
  /// width are > 0) and simulate dt_s ahead. Channels beyond pulses.size() get no pulse.
  void advance(double dt_s, std::span<const ChannelPulse> pulses) noexcept;
  /// Simulate dt_s without new pulses.
  void advance(double dt_s) noexcept { advance(dt_s, {}); }

  void set_resistance(double resistance_Nms) noexcept;
  double resistance() const noexcept { return resistance_Nms_; }
  /// A torque applied at the crank by another machine (the ergometer's motor and a
  /// calibration weight, plants/motorised_ergometer.hpp), held until changed; N m,
  /// positive in the cycling direction. Non-finite values are ignored.
  void set_external_torque_Nm(double torque_Nm) noexcept;
  double external_torque_Nm() const noexcept { return external_torque_Nm_; }

  double time_s() const noexcept { return time_s_; }
  /// Encoder reading (10-bit quantised) in [0, 2 pi), at the last sensor sample.
  double crank_angle_rad() const noexcept { return encoder_.angle_rad(); }
  /// Cadence from the encoder (differentiated, low-pass filtered), rpm.
  double cadence_rpm() const noexcept;
  double true_crank_angle_rad() const noexcept;  ///< in [0, 2 pi)
  double true_cadence_rpm() const noexcept;
  /// Sum of the muscle torques at the crank (the active drive torque), N m.
  double active_torque_Nm() const noexcept { return active_torque_Nm_; }
  /// Brake power at the trainer, R w^2 (W).
  double trainer_power_W() const noexcept;
  /// Completed crank revolutions since the start.
  double revolutions() const noexcept;

  std::size_t muscle_count() const noexcept { return muscles_.size(); }
  double activation(std::size_t muscle) const noexcept { return muscles_[muscle].activation; }
  double fitness(std::size_t muscle) const noexcept { return muscles_[muscle].fitness; }
  /// Largest pulse width / current ever received on a channel (safety checks in tests).
  double max_received_pulse_width_us(int channel) const noexcept;
  double max_received_current_mA(int channel) const noexcept;

  const CyclistParameters& parameters() const noexcept { return p_; }
  /// False once a state (time, crank speed, noise, a muscle's activation or fitness) is NaN
  /// or infinite: the rider diverged, and a trial on it would stop at once.
  bool state_finite() const noexcept;

 private:
  struct PulseEvent {
    double time_s = -1e9;
    double recruitment = 0.0;
  };
  static constexpr int kEventSlots = 64;
  struct MuscleState {
    std::array<PulseEvent, kEventSlots> events{};
    int newest = 0;
    double activation = 0.0;
    double fitness = 1.0;
    double rise_factor = 0.0;  // 1 - exp(-h / t_act)
    double fall_factor = 0.0;
  };
  /// Per-step copy of a muscle with non-zero drive, with its moment-arm coefficients:
  /// arm = arm_knee dk + arm_hip dh, joint velocity = (primary_knee dk + primary_hip dh) w.
  struct ActiveMuscle {
    int side = 0;
    double primary_knee = 0.0, primary_hip = 0.0, arm_knee = 0.0, arm_hip = 0.0;
    double inv_max_velocity = 0.0, max_lengthening = 1.0, drive_Nm = 0.0;
  };
  void collect_active_muscles() noexcept;
  double excitation(const MuscleState& m, const MuscleParameters& mp, double t) const noexcept;
  double recruitment(const MuscleParameters& mp, const ChannelPulse& pulse) const noexcept;
  /// theta'' and the active torque at (theta, w) with activations held.
  double acceleration(double theta, double omega, double& active_torque) const noexcept;
  void step(double h) noexcept;
  void set_step_factors(double h) noexcept;

  CyclistParameters p_;
  LegDynamicsTable table_;
  CrankEncoder encoder_;
  SeededRandom random_;
  std::vector<MuscleState> muscles_;
  std::array<ActiveMuscle, kMaxStimChannels> geometry_{};
  std::array<ActiveMuscle, kMaxStimChannels> active_{};
  int active_count_ = 0;
  std::array<double, kMaxStimChannels> max_pw_{};
  std::array<double, kMaxStimChannels> max_current_{};
  double time_s_ = 0.0;
  double theta_ = 0.0;
  double start_theta_ = 0.0;
  double omega_ = 0.0;
  double resistance_Nms_ = 0.0;
  double noise_Nm_ = 0.0;
  double next_sensor_time_s_ = 0.0;
  double active_torque_Nm_ = 0.0;
  double external_torque_Nm_ = 0.0;
  double factors_step_s_ = -1.0;
};

}  // namespace fesctl::plants
