#pragma once
// Motor-assisted FES cycling (thesis §4.4.2, Fig. 4.11): two independent feedback loops on a
// trike with an auxiliary motor at the crank.
//
//   fast loop   the motor torque holds the cadence: PI by pole placement (2.29)-(2.41) for a
//               first-order model of the crank speed under the motor torque,
//                 J dω/dt = τ_M − d ω  →  ω(k) = b q^-1/(1 − a q^-1) τ_M(k),
//                 a = e^{−d Ts/J}, b = (1 − a)/d (in rpm per N m: × 60/2π),
//               with integral action R̄_d = Δ and a double closed-loop pole p = e^{−Ts/t}
//               (t = t_r/2, the rise time split over the two poles as for (2.55)):
//                 (1 − a q^-1) Δ + b q^-1 (s0 + s1 q^-1) = (1 − p q^-1)^2
//                 s0 = (1 + a − 2p)/b,  s1 = (p^2 − a)/b,  R = Δ,  T = S(1) = (1 − p)^2/b
//               (T constant: the reference model b T q^-1/(1 − p q^-1)^2 has unit gain and
//               no zero), torque limited to [min, max] with a dead-beat windup observer
//               (2.76)-(2.77);
//   slow loop   the pulse width holds the rider's power, averaged over each revolution
//               (6.4)-(6.5): the self-tuning controller of self_tuning_torque.hpp on the
//               torque reference W_r/ω_r (6.3) (the motor keeps ω ≈ ω_r);
//   throttle    instead of the slow loop, the pulse width is set by hand (Fig. 4.9): the
//               motor still holds the cadence and makes up what the legs do not deliver.
//
// The bandwidths are separated as the thesis asks (§6.4: "the cadence control loop has a
// significantly larger bandwidth than the torque control loop"): the motor loop runs every
// stimulation period, the power loop once per revolution.
//
// step() allocates and throws nothing; constructors validate and may throw.
#include <cstddef>

#include "fesctl/control/rst.hpp"
#include "fesctl/control/self_tuning_torque.hpp"

namespace fesctl::control {

/// The first-order design model of the crank speed under the motor torque.
struct MotorCadenceModel {
  double inertia_kgm2 = 2.5;                ///< J: crank, legs and trike reduced to the crank
  double damping_Nms = 0.45;                ///< d: viscous friction and trainer brake at the crank
  double Ts_s = 0.05;                       ///< the motor loop's period
  double pole() const noexcept;             ///< a = e^{−d Ts/J}
  double gain_rpm_per_Nm() const noexcept;  ///< b = (1 − a)/d × 60/2π
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// The PI (R = 1 − q^-1, S = s0 + s1 q^-1, T = t0) of the closed form above.
struct MotorCadencePi {
  double s0 = 0.0, s1 = 0.0, t0 = 0.0;
};

/// Closed-loop pole for a rise time t_r split over a double pole: e^{−2 Ts/t_r}; 0 for t_r = 0.
double double_pole_for_rise_time(double rise_time_s, double Ts_s) noexcept;

/// The closed form above; false (out untouched) for b <= 0 or not finite, or a, p outside [0, 1).
bool design_motor_cadence_pi(double a, double b, double p, MotorCadencePi& out) noexcept;

/// Mean of a signal over one crank revolution, closed when the measured angle wraps past
/// 0 (falls by more than pi) (6.4)-(6.5). The first, partial revolution is not reported.
class RevolutionMean {
 public:
  /// True when this sample closed a revolution (then mean() is that revolution's mean).
  bool add(double angle_rad, double value) noexcept;
  double mean() const noexcept { return mean_; }
  std::size_t revolutions() const noexcept { return revolutions_; }
  void reset() noexcept;

 private:
  bool started_ = false, full_ = false;
  double last_angle_ = 0.0, sum_ = 0.0, mean_ = 0.0;
  std::size_t n_ = 0, revolutions_ = 0;
};

struct MotorAssistSettings {
  MotorCadenceModel model;
  double cadence_rise_time_s = 0.6;  ///< of the motor loop
  double min_motor_torque_Nm = -10.0;
  double max_motor_torque_Nm = 25.0;
  double reference_cadence_rpm = 40.0;  ///< ω_r of (6.3)
  SelfTuningTorqueSettings power;       ///< the slow loop (per revolution)
  void validate() const;
};

struct MotorAssistOutput {
  double motor_torque_Nm = 0.0;
  double pulse_width_us = 0.0;
  bool revolution = false;       ///< this step closed a revolution (the slow loop ran)
  double rider_power_W = 0.0;    ///< revolution mean of ω m_A, the last closed revolution
  double rider_torque_Nm = 0.0;  ///< revolution mean of m_A, the last closed revolution
};

class MotorAssistedCycling {
 public:
  explicit MotorAssistedCycling(const MotorAssistSettings& settings);

  /// One motor-loop period. rider_power_reference_W is W_r (power loop) and throttle_us < 0;
  /// with throttle_us >= 0 the pulse width is the throttle's (Fig. 4.9) and the power loop
  /// waits (it restarts from rest at the threshold when the throttle is released).
  MotorAssistOutput step(double reference_rpm, double rider_power_reference_W, double throttle_us,
                         double cadence_rpm, double angle_rad, double rider_torque_Nm) noexcept;
  /// Motor torque u0 holding the cadence r0 (bumpless start), the power loop at rest.
  void reset(double motor_torque_Nm, double cadence_rpm) noexcept;

  const MotorCadencePi& motor_design() const noexcept { return pi_; }
  double motor_pole() const noexcept { return p_; }
  const SelfTuningTorqueController& power_loop() const noexcept { return power_; }
  const MotorAssistSettings& settings() const noexcept { return s_; }

 private:
  MotorAssistSettings s_;
  double p_;
  MotorCadencePi pi_;
  Rst motor_;
  SelfTuningTorqueController power_;
  RevolutionMean torque_mean_, power_mean_;
  double pulse_width_us_ = 0.0;
  bool throttled_ = false;
  MotorAssistOutput last_;
};

}  // namespace fesctl::control
