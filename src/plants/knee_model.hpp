#pragma once
// The virtual knee of seed 003 (Schauer & Hunt, IFAC 2000): the seated subject's shank-foot
// swings about the knee, the quadriceps extends it. Extension phi from the hanging shank,
// Theta = phi / phi_full as the electrogoniometer gives it (§2):
//
//   J phi'' = M_q + M_ext - mgl sin(phi) - k_e (E - E(0)) - (d_0 + d_e E) phi' - M_stop
//   E = exp(lambda (phi - phi_full)),  M_stop = k_stop (phi - phi_full) beyond full extension
//   M_q = M_max f a G(Theta) FV(phi'),  G = exp(-((Theta - Theta_opt)/w)^2),
//   FV = clamp(1 - phi'/v_max, 0, FV_max)
//
// Stimulation: 20 Hz pulses of current I and pulse width pw, the pulse width held over each
// Ts = 100 ms sample (two pulses). A pulse recruits r = 1 - exp(-softplus(I pw - q_thr)/q_sat)
// (a smooth threshold, then a saturating rise) and excites the muscle for one pulse period
// after the contraction delay t_d; the activation a and the fitness f follow the shared laws
// of muscle_dynamics.hpp. M_ext is the disturbance: > 0 lifts the shank, < 0 pushes it down.
//
// The parameters (knee_parameters.hpp, docs/knee.md) make the sampled plant linearise near
// Theta = 0.7, 150 us to model (14), 0.0005534 q^-2 / (1 - 1.21 q^-1 + 0.41 q^-2), and towards
// Theta = 0.3 give a 5.5x larger gain with less damped poles, as §3 reports.
//
// Integration: RK4 with step h (1 ms) for (phi, phi'), activation and fatigue per step with the
// excitation and activation held. step() allocates and throws nothing.
#include <array>
#include <complex>
#include <cstdint>
#include <vector>

#include "fesctl/model/transfer_function.hpp"
#include "fesctl/plants/knee_parameters.hpp"
#include "fesctl/plants/seeded_random.hpp"

namespace fesctl::plants {

/// The state at a sample instant. previous_recruitment is the recruitment of the previous
/// sample's pulses, still exciting the muscle for the first contraction_delay_s of this one.
struct KneeState {
  double extension_rad = 0.0;
  double velocity_rad_s = 0.0;
  double activation = 0.0;
  double previous_recruitment = 0.0;
  double fitness = 1.0;
};

/// Recruitment of one pulse of width pulse_width_us at the parameters' current (0 for pw <= 0).
double knee_recruitment(const KneeParameters& p, double pulse_width_us) noexcept;
/// Net static moment at Theta (muscle at recruitment r and fitness f minus gravity and passive).
double knee_static_moment_Nm(const KneeParameters& p, double angle, double recruitment,
                             double fitness = 1.0) noexcept;
/// Equilibrium Theta for a constant pulse width (fitness f), the static curve of §2.1.
double knee_static_angle(const KneeParameters& p, double pulse_width_us, double fitness = 1.0);
/// Pulse width that holds Theta = angle (fitness f). Throws std::invalid_argument naming the
/// angle when it needs more than full recruitment or more than max_pulse_width_us.
double knee_equilibrium_pulse_width_us(const KneeParameters& p, double angle, double fitness = 1.0);
/// The static curve: knee_static_angle at each pulse width.
std::vector<double> knee_static_curve(const KneeParameters& p, const std::vector<double>& pulse_width_us);

/// Advances `s` by one sample Ts with recruitment r (this sample's pulses) and external moment
/// held, without noise. Deterministic; allocation-free.
void advance_knee_sample(const KneeParameters& p, KneeState& s, double recruitment,
                         double external_moment_Nm) noexcept;

/// The sampled plant linearised at an equilibrium (fitness 1): the Jacobian of the one-sample
/// map in (phi, phi', a, r_prev) by central differences, as a transfer function pw (us) -> Theta.
struct KneeLinearisation {
  double angle = 0.0;
  double pulse_width_us = 0.0;
  model::TransferFunction plant;              ///< full order (3 poles; zero pole removed)
  std::array<std::complex<double>, 2> dominant_poles{};  ///< the pendulum pair (largest |z|)
  double damping_ratio = 0.0;                 ///< of the dominant pair, via s = ln(z) / Ts
  double natural_frequency_rad_s = 0.0;
};
KneeLinearisation linearise_knee(const KneeParameters& p, double angle);

class VirtualKnee {
 public:
  /// Validates the parameters (throws std::invalid_argument); starts at rest (Theta = 0).
  explicit VirtualKnee(KneeParameters parameters, std::uint64_t seed = 1);

  /// One sample: pulse width (saturated to [0, max_pulse_width_us]; NaN gives no pulse) and
  /// external moment (N m) held for Ts. Returns the goniometer reading at the sample's end.
  double step(double pulse_width_us, double external_moment_Nm = 0.0) noexcept;
  /// Puts the knee at rest at the equilibrium of a constant pulse width (current fitness).
  void settle_at(double pulse_width_us);

  double angle() const noexcept { return s_.extension_rad / p_.full_extension_rad; }  ///< true Theta
  double measured_angle() const noexcept { return measured_; }  ///< last goniometer reading
  double time_s() const noexcept { return time_s_; }
  const KneeState& state() const noexcept { return s_; }
  /// Pulse width actually delivered in the last sample, and how many samples were saturated.
  double applied_pulse_width_us() const noexcept { return applied_pw_; }
  long saturated_samples() const noexcept { return saturated_samples_; }
  const KneeParameters& parameters() const noexcept { return p_; }

 private:
  KneeParameters p_;
  SeededRandom random_;
  KneeState s_;
  double time_s_ = 0.0;
  double measured_ = 0.0;
  double applied_pw_ = 0.0;
  long saturated_samples_ = 0;
};

}  // namespace fesctl::plants
