#pragma once
// Virtual foot for drop-foot stimulation (Seel/Schauer/Raisch 2013 §3-§5): tibialis
// anterior stimulated at 50 Hz with a normalised pulse width u in [0, 1] (§3 scales the
// range from the contraction threshold to the largest tolerated pulse width onto [0, 1]),
// and the foot pitch angle seen by an inertial sensor, normalised to [0, 1].
//
// Per stimulation period (Ts = 20 ms), integrated with `substeps` explicit steps:
//   recruitment   z = clamp((u - u_thr)/(u_sat - u_thr), 0, 1),
//                 rho = (1 - sigma) z + sigma z^2 (3 - 2 z)   (sigma: S-shape, steepest mid-range)
//   delay         rho is applied activation_delay_samples periods later
//   activation    a'  = (rho_delayed - a)/tau_act
//   fatigue       f'  = -a f/tau_fat + (1 - f)/tau_rec                (slow drift, Bild 7)
//   ankle         x'' = w^2 (g s f a - x - kappa (x - x_c))/(1 + kappa) - 2 zeta w x'
//   creep         x_c' = (x - x_c)/tau_creep
// with x the normalised pitch above rest (x = 0: relaxed foot), w, zeta the passive ankle
// natural frequency and damping, and a viscoelastic (Maxwell) element kappa/tau_creep.
// A step in activation first moves the foot to g/(1+kappa) and then creeps to g with
// time constant tau_creep (1 + kappa): with the default numbers this is close to the
// identified model (7), q^-10 (1.0494 - 1.0174 q^-1)/(1 - 0.9816 q^-1): fast to static
// gain ratio 1/1.678, slow pole exp(-0.02 / 1.08 s) = 0.9816, delay 7 + ~2-3 periods of
// activation and ankle lag. An output-error fit of a first-order model with delay to
// typical profiles (the session's identification) gives
// q^-10 (1.007 - 0.981 q^-1)/(1 - 0.985 q^-1) for seed 1.
// Stride-to-stride variability: each stride draws a muscle gain factor s ~ N(1, sd) and
// a sensor offset; the measurement adds white noise. All randomness comes from one
// member generator seeded by `seed`, so a copy of the foot reproduces the same future.
#include <random>
#include <vector>

namespace fesctl::plants {

struct FootParameters {
  double Ts_s = 0.02;
  int substeps = 10;
  double recruitment_threshold = 0.08;   ///< normalised pulse width
  double recruitment_saturation = 0.95;  ///< normalised pulse width
  double recruitment_sigmoid = 0.0;      ///< 0: linear ramp, 1: S-shaped (smoothstep)
  int activation_delay_samples = 7;
  double activation_time_constant_s = 0.02;
  double muscle_gain = 1.75;              ///< static normalised angle per unit activation
  double creep_ratio = 0.678;             ///< kappa
  double creep_time_constant_s = 0.642;   ///< tau_creep
  double ankle_natural_frequency_hz = 6.0;
  double ankle_damping_ratio = 0.9;
  double fatigue_time_constant_s = 400.0;
  double recovery_time_constant_s = 800.0;
  double sensor_noise_std = 0.01;         ///< normalised angle
  double stride_gain_std = 0.04;          ///< relative
  double stride_offset_std = 0.01;        ///< normalised angle
  unsigned seed = 1;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

class VirtualFoot {
 public:
  explicit VirtualFoot(const FootParameters& parameters = {});

  /// Starts a stride: draws its muscle gain factor and sensor offset.
  void begin_stride();
  /// One stimulation period with normalised pulse width u (clipped into [0, 1]; NaN
  /// counts as 0). Returns the measured normalised pitch at the end of the period.
  double step(double u);
  /// Noise-free normalised pitch x.
  double angle() const { return x_; }
  double fatigue() const { return fatigue_; }
  double stride_gain() const { return stride_gain_; }
  const FootParameters& parameters() const { return p_; }
  /// False once a state (activation, fatigue, angle, velocity, creep, delay line) is NaN or
  /// infinite: the foot diverged, and every later stride on it would too.
  bool state_finite() const;

 private:
  FootParameters p_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<double> delay_line_;
  std::size_t delay_head_ = 0;
  double activation_ = 0.0;
  double fatigue_ = 1.0;
  double x_ = 0.0;
  double v_ = 0.0;
  double x_creep_ = 0.0;
  double stride_gain_ = 1.0;
  double stride_offset_ = 0.0;
};

}  // namespace fesctl::plants
