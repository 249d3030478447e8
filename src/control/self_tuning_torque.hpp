#pragma once
// Self-tuning control of the revolution-averaged active crank torque by the pulse width
// (thesis §6.4, isokinetic work-rate control). Sampled once per crank revolution (at 0 deg):
//
//   model (6.6)        y(k) = b q^-1 (u(k) - u_thr) + x(k)
//   RLS (6.7)-(6.9)    b^(k) from phi = u(k-1) - u_thr and y(k), forgetting factor lambda
//   redesign (6.10)    pole placement for q^-1 b^(k): R̄_d = Δ = 1 - q^-1, S̄_d = 1 + q^-1,
//                      no cancellation, incomplete separation Ā_cl = A_r A_o with first-order
//                      A_r, A_o from rise times in revolutions (2.55), deg Ā_cl <= 2 (6.11),
//                      dead-beat windup observer A_aw = 1
//   control            R u = T r - S y with u saturated to [u_thr, u_max] (2.76)-(2.77)
//
// Closed form of the design (Ā = Δ, B̄ = b (q^-1 + q^-2), Ā_cl = 1 + c1 q^-1 + c2 q^-2,
// c1 = -(a_r + a_o), c2 = a_r a_o; R̄ = 1 + r1 q^-1, S̄ = s0 solve R̄ Ā + S̄ B̄ = Ā_cl):
//
//   s0 = (1 + c1 + c2) / (2 b),  r1 = (1 + c1 - c2) / 2
//   R = Δ R̄ = 1 + (r1 - 1) q^-1 - r1 q^-2,  S = s0 (1 + q^-1),
//   T = A_o A_r(1) / b = (1 - a_r)(1 - a_o q^-1) / b                          (2.54)
//
// so the reference model is H_r = (1 - a_r) q^-1 / (1 - a_r q^-1) (2.51). design_torque_rst()
// equals design::synthesize() for this problem (property test); it allocates nothing.
//
// When b^ is not trustworthy — b^ <= min_gain (no redesign is possible for b <= 0, and a small
// positive b^ would make S and T huge) or fewer than min_updates excited RLS samples so far —
// the controller keeps the last accepted design (at first the design for b^(0)) and counts
// the revolution in held_designs(). Revolutions at u = u_thr carry no information about b
// (phi = 0): the RLS leaves b^ as it is and its covariance is bounded (max_covariance).
//
// W_r = 0 (r(k) <= 0, with off_at_zero_reference): the torque comes down along H_r as designed;
// once the model (6.6) predicts less than off_torque_Nm, b^ (u - u_thr) <= off_torque_Nm (the
// descent is asymptotic: without noise u never reaches u_thr), the stimulation is switched off
// (u = 0), so the motor alone turns the legs — the thesis' "at zero work rate, the legs are
// solely turned by the motor" (§6.1); u_thr lies where the most sensitive muscles already
// produce torque. [u_thr, u_max] is the range while stimulating; below u_thr the model (6.6)
// does not hold (the torque is 0, not b (u - u_thr) < 0), so a revolution under u = 0 does not
// update the RLS, and the RST restarts from a rider at rest at the threshold (u = u_thr,
// r = y = 0) when the reference returns, as at the start.
//
// step() allocates and throws nothing; the constructor validates and may throw.
#include <array>
#include <cstddef>

#include "fesctl/control/rst.hpp"
#include "fesctl/ident/rls.hpp"

namespace fesctl::control {

/// The RST coefficients of the per-revolution design, lowest power of q^-1 first.
struct TorqueRst {
  std::array<double, 3> R{1.0, 0.0, 0.0};
  std::array<double, 2> S{0.0, 0.0};
  std::array<double, 2> T{0.0, 0.0};
};

/// Pole of the first-order rise-time polynomial 1 - e^{-Ts/t_r} q^-1 (2.55) for a rise time
/// in samples (here crank revolutions): e^{-1/n}; 0 for n = 0 (dead beat).
double rise_time_pole(double rise_time_samples) noexcept;

/// The closed form above. Returns false and leaves `out` untouched when b is not finite or
/// b <= 0 (no controller exists), or a pole is outside [0, 1).
bool design_torque_rst(double b, double a_r, double a_o, TorqueRst& out) noexcept;

struct SelfTuningTorqueSettings {
  double threshold_us = 100.0;              ///< u_thr, from Test T (thesis: 100 us)
  double max_pulse_width_us = 500.0;        ///< u_max
  double reference_rise_revolutions = 6.0;  ///< t_r^{A_r} (thesis Fig. 6.7: 6)
  double observer_rise_revolutions = 4.0;   ///< t_r^{A_o} (thesis Fig. 6.7: 4)
  double forgetting_factor = 0.95;          ///< lambda (experiment: 0.95; advised 0.98 <= lambda < 1)
  double initial_gain_Nm_per_us = 0.05;     ///< b^(0)
  double initial_covariance = 1e-3;         ///< P(0), (N m / us)^2
  double max_covariance = 1e-2;             ///< P is held at most here (no excitation at u_thr)
  double min_gain_Nm_per_us = 1e-4;         ///< b^ at or below: no redesign
  int min_updates = 3;                      ///< excited RLS samples before the first redesign
  double min_excitation_us = 1.0;           ///< phi below this is not counted as excited
  bool off_at_zero_reference = true;        ///< r <= 0: stimulation off (u = 0), not u_thr
  double off_torque_Nm = 0.25;              ///< r <= 0 and b^ (u - u_thr) below this: off
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

class SelfTuningTorqueController {
 public:
  explicit SelfTuningTorqueController(const SelfTuningTorqueSettings& settings);

  /// Revolution k (the crank passes 0 deg): y(k) the active torque averaged over the revolution
  /// just ended (under u(k-1)), r(k) the reference. Returns u(k), held for the next revolution.
  double step(double reference_Nm, double measured_Nm) noexcept;
  /// Starts at u(-1) = u0 with r = y = 0 histories (a rider at rest at the threshold: u0 = u_thr).
  void reset(double u0) noexcept;
  /// True when the last step() stimulates (u >= u_thr), false when it switched the stimulation off.
  bool stimulating() const noexcept { return stimulating_; }
  std::size_t off_revolutions() const noexcept { return off_; }

  double pulse_width_us() const noexcept { return u_prev_; }  ///< 0 while switched off
  double gain_estimate() const noexcept { return rls_.theta(0); }
  double covariance() const noexcept { return rls_.covariance(0, 0); }
  /// b^ used by the controller now (the last accepted design).
  double design_gain() const noexcept { return design_gain_; }
  bool trusted() const noexcept { return trusted_; }
  std::size_t redesigns() const noexcept { return redesigns_; }
  std::size_t held_designs() const noexcept { return held_; }
  const TorqueRst& rst() const noexcept { return design_; }
  double reference_pole() const noexcept { return a_r_; }
  double observer_pole() const noexcept { return a_o_; }
  const SelfTuningTorqueSettings& settings() const noexcept { return s_; }

 private:
  bool apply(double b) noexcept;

  SelfTuningTorqueSettings s_;
  double a_r_, a_o_;
  ident::RecursiveLeastSquares rls_;
  Rst rst_;
  TorqueRst design_;
  double design_gain_ = 0.0;
  double u_prev_ = 0.0;
  int excited_ = 0;
  bool trusted_ = false;
  bool stimulating_ = true;
  std::size_t redesigns_ = 0, held_ = 0, off_ = 0;
};

}  // namespace fesctl::control
