#include "fesctl/plants/foot_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fesctl::plants {

namespace {
void require(bool ok, const char* field, double value, const char* what) {
  if (!ok)
    throw std::invalid_argument(std::string("FootParameters.") + field + " must be " + what +
                                ", got " + std::to_string(value));
}
}  // namespace

void FootParameters::validate() const {
  require(Ts_s > 0.0 && std::isfinite(Ts_s), "Ts_s", Ts_s, "> 0");
  require(substeps >= 1 && substeps <= 1000, "substeps", substeps, "in [1, 1000]");
  require(recruitment_threshold >= 0.0 && recruitment_threshold < 1.0, "recruitment_threshold",
          recruitment_threshold, "in [0, 1)");
  require(recruitment_saturation > recruitment_threshold, "recruitment_saturation",
          recruitment_saturation, "> recruitment_threshold");
  require(recruitment_sigmoid >= 0.0 && recruitment_sigmoid <= 1.0, "recruitment_sigmoid",
          recruitment_sigmoid, "in [0, 1]");
  require(activation_delay_samples >= 0 && activation_delay_samples <= 100,
          "activation_delay_samples", activation_delay_samples, "in [0, 100]");
  require(activation_time_constant_s > 0.0, "activation_time_constant_s",
          activation_time_constant_s, "> 0");
  require(muscle_gain > 0.0 && std::isfinite(muscle_gain), "muscle_gain", muscle_gain, "> 0");
  require(creep_ratio >= 0.0, "creep_ratio", creep_ratio, ">= 0");
  require(creep_time_constant_s > 0.0, "creep_time_constant_s", creep_time_constant_s, "> 0");
  require(ankle_natural_frequency_hz > 0.0, "ankle_natural_frequency_hz",
          ankle_natural_frequency_hz, "> 0");
  require(ankle_damping_ratio > 0.0, "ankle_damping_ratio", ankle_damping_ratio, "> 0");
  require(fatigue_time_constant_s > 0.0, "fatigue_time_constant_s", fatigue_time_constant_s, "> 0");
  require(recovery_time_constant_s > 0.0, "recovery_time_constant_s", recovery_time_constant_s,
          "> 0");
  require(sensor_noise_std >= 0.0, "sensor_noise_std", sensor_noise_std, ">= 0");
  require(stride_gain_std >= 0.0 && stride_gain_std < 0.5, "stride_gain_std", stride_gain_std,
          "in [0, 0.5)");
  require(stride_offset_std >= 0.0, "stride_offset_std", stride_offset_std, ">= 0");
  // Explicit integration must resolve the ankle dynamics.
  const double h = Ts_s / substeps;
  const double w = 2.0 * std::numbers::pi * ankle_natural_frequency_hz;
  require(h * w < 0.5 && h < 0.5 * activation_time_constant_s, "substeps", substeps,
          "large enough that Ts_s/substeps resolves the ankle and activation dynamics");
  // Every other state is integrated by explicit Euler too: a step longer than its time
  // constant would make it diverge within a stride and leave NaN for the next one.
  require(h < 0.5 * creep_time_constant_s, "creep_time_constant_s", creep_time_constant_s,
          "longer than 2 Ts_s/substeps (explicit integration)");
  require(h * (1.0 / fatigue_time_constant_s + 1.0 / recovery_time_constant_s) < 0.5,
          "fatigue_time_constant_s", fatigue_time_constant_s,
          "with recovery_time_constant_s longer than 2 Ts_s/substeps (explicit integration)");
}

VirtualFoot::VirtualFoot(const FootParameters& parameters)
    : p_(parameters), rng_(parameters.seed) {
  p_.validate();
  delay_line_.assign(static_cast<std::size_t>(p_.activation_delay_samples) + 1, 0.0);
}

bool VirtualFoot::state_finite() const {
  bool finite = std::isfinite(activation_) && std::isfinite(fatigue_) && std::isfinite(x_) &&
                std::isfinite(v_) && std::isfinite(x_creep_);
  for (double d : delay_line_) finite = finite && std::isfinite(d);
  return finite;
}

void VirtualFoot::begin_stride() {
  stride_gain_ = std::max(0.5, 1.0 + p_.stride_gain_std * normal_(rng_));
  stride_offset_ = p_.stride_offset_std * normal_(rng_);
}

double VirtualFoot::step(double u) {
  const double u_clipped = std::isfinite(u) ? std::clamp(u, 0.0, 1.0) : 0.0;
  const double z = std::clamp((u_clipped - p_.recruitment_threshold) /
                                  (p_.recruitment_saturation - p_.recruitment_threshold),
                              0.0, 1.0);
  // Recruitment: a blend of the linear ramp and the S-shaped smoothstep z^2 (3 - 2z).
  const double sigmoid = p_.recruitment_sigmoid;
  const double recruited = (1.0 - sigmoid) * z + sigmoid * z * z * (3.0 - 2.0 * z);
  // Delay line: the value written now comes out activation_delay_samples periods later.
  delay_line_[delay_head_] = recruited;
  delay_head_ = (delay_head_ + 1) % delay_line_.size();
  const double drive = delay_line_[delay_head_];

  const double h = p_.Ts_s / p_.substeps;
  const double w = 2.0 * std::numbers::pi * p_.ankle_natural_frequency_hz;
  const double kappa = p_.creep_ratio;
  for (int i = 0; i < p_.substeps; ++i) {
    activation_ += h * (drive - activation_) / p_.activation_time_constant_s;
    fatigue_ += h * (-activation_ * fatigue_ / p_.fatigue_time_constant_s +
                     (1.0 - fatigue_) / p_.recovery_time_constant_s);
    const double target = p_.muscle_gain * stride_gain_ * fatigue_ * activation_;
    const double accel =
        w * w * (target - x_ - kappa * (x_ - x_creep_)) / (1.0 + kappa) - 2.0 * p_.ankle_damping_ratio * w * v_;
    v_ += h * accel;  // semi-implicit Euler: velocity first, then position
    x_ += h * v_;
    x_creep_ += h * (x_ - x_creep_) / p_.creep_time_constant_s;
  }
  return x_ + stride_offset_ + p_.sensor_noise_std * normal_(rng_);
}

}  // namespace fesctl::plants
