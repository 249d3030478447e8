#pragma once
// The trike's crank sensor (seed 000 §2.1, thesis §4.4.2): an absolute shaft encoder with
// `bits` resolution (10 bits: 1024 codes per turn) sampled every sensor period, and the
// cadence obtained by differentiation and low-pass filtering of the sampled angle:
//
//   raw(k)    = (theta_u(k) - theta_u(k - W)) / (W Ts)       theta_u = unwrapped codes
//   omega(k)  = omega(k-1) + alpha (raw(k) - omega(k-1)),    alpha = 1 - exp(-Ts / tau_f)
//
// Allocates nothing after construction.
#include <array>

namespace fesctl::plants {

class CrankEncoder {
 public:
  static constexpr int kMaxWindow = 64;
  /// window_samples W in 1..kMaxWindow; throws std::invalid_argument otherwise.
  CrankEncoder(int bits, double sample_period_s, int window_samples, double filter_time_constant_s);
  /// One sample of the true crank angle (any real value).
  void sample(double true_angle_rad) noexcept;
  /// Last quantised angle in [0, 2 pi).
  double angle_rad() const noexcept { return angle_rad_; }
  /// Filtered cadence estimate.
  double cadence_rad_s() const noexcept { return cadence_rad_s_; }
  double resolution_rad() const noexcept { return resolution_rad_; }
  /// Start the estimator as if the crank had turned at cadence for a while.
  void reset(double true_angle_rad, double cadence_rad_s) noexcept;

 private:
  double quantise(double true_angle_rad) const noexcept;
  double resolution_rad_;
  double period_s_;
  int window_;
  double alpha_;
  std::array<double, kMaxWindow + 1> history_{};  // unwrapped quantised angles
  int head_ = 0;
  int count_ = 0;
  double angle_rad_ = 0.0;
  double unwrapped_rad_ = 0.0;
  double cadence_rad_s_ = 0.0;
};

}  // namespace fesctl::plants
