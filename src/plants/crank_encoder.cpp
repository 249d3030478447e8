#include "fesctl/plants/crank_encoder.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::plants {

CrankEncoder::CrankEncoder(int bits, double sample_period_s, int window_samples,
                           double filter_time_constant_s)
    : resolution_rad_(0.0), period_s_(sample_period_s), window_(window_samples), alpha_(1.0) {
  if (bits < 4 || bits > 24) {
    throw std::invalid_argument("encoder bits must be in 4..24, got " + std::to_string(bits));
  }
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) {
    throw std::invalid_argument("encoder sample period must be > 0, got " + std::to_string(sample_period_s));
  }
  if (window_samples < 1 || window_samples > kMaxWindow) {
    throw std::invalid_argument("cadence window must be 1.." + std::to_string(kMaxWindow) +
                                " samples, got " + std::to_string(window_samples));
  }
  if (!(filter_time_constant_s >= 0.0) || !std::isfinite(filter_time_constant_s)) {
    throw std::invalid_argument("cadence filter time constant must be >= 0, got " +
                                std::to_string(filter_time_constant_s));
  }
  resolution_rad_ = stim::kTwoPi / static_cast<double>(1L << bits);
  alpha_ = filter_time_constant_s > 0.0 ? 1.0 - std::exp(-sample_period_s / filter_time_constant_s) : 1.0;
}

double CrankEncoder::quantise(double true_angle_rad) const noexcept {
  const double code = std::floor(stim::wrap_angle(true_angle_rad) / resolution_rad_);
  return stim::wrap_angle(code * resolution_rad_);
}

void CrankEncoder::reset(double true_angle_rad, double cadence_rad_s) noexcept {
  angle_rad_ = quantise(true_angle_rad);
  unwrapped_rad_ = angle_rad_;
  for (int i = 0; i <= kMaxWindow; ++i) {
    history_[static_cast<std::size_t>(i)] = unwrapped_rad_ - cadence_rad_s * period_s_ * (kMaxWindow - i);
  }
  head_ = kMaxWindow;
  count_ = kMaxWindow + 1;
  cadence_rad_s_ = cadence_rad_s;
}

void CrankEncoder::sample(double true_angle_rad) noexcept {
  const double measured = quantise(true_angle_rad);
  // Unwrap: the crank turns far less than half a turn per sample.
  unwrapped_rad_ += std::remainder(measured - angle_rad_, stim::kTwoPi);
  angle_rad_ = measured;
  head_ = (head_ + 1) % (kMaxWindow + 1);
  history_[static_cast<std::size_t>(head_)] = unwrapped_rad_;
  if (count_ < kMaxWindow + 1) ++count_;
  const int span = count_ - 1 < window_ ? count_ - 1 : window_;
  if (span < 1) return;
  const int tail = (head_ - span + kMaxWindow + 1) % (kMaxWindow + 1);
  const double raw = (unwrapped_rad_ - history_[static_cast<std::size_t>(tail)]) / (span * period_s_);
  cadence_rad_s_ += alpha_ * (raw - cadence_rad_s_);
}

}  // namespace fesctl::plants
