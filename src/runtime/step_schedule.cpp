#include "fesctl/runtime/step_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::runtime {

StepSchedule::StepSchedule(double initial) : StepSchedule(initial, {}) {}

StepSchedule::StepSchedule(double initial, std::vector<Step> steps)
    : initial_(initial), steps_(std::move(steps)) {
  if (!std::isfinite(initial_)) {
    throw std::invalid_argument(fmt::format("StepSchedule: initial value {} is not finite", initial_));
  }
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const Step& s = steps_[i];
    if (!std::isfinite(s.t_s) || s.t_s < 0.0 || !std::isfinite(s.value)) {
      throw std::invalid_argument(
          fmt::format("StepSchedule: step {} (t_s = {}, value = {}) is invalid", i, s.t_s, s.value));
    }
    if (i > 0 && !(s.t_s > steps_[i - 1].t_s)) {
      throw std::invalid_argument(fmt::format(
          "StepSchedule: step {} time {} s is not after step {} time {} s", i, s.t_s, i - 1,
          steps_[i - 1].t_s));
    }
  }
}

double StepSchedule::value_at(double t_s) const noexcept {
  const auto it = std::upper_bound(steps_.begin(), steps_.end(), t_s,
                                   [](double t, const Step& s) { return t < s.t_s; });
  return it == steps_.begin() ? initial_ : std::prev(it)->value;
}

}  // namespace fesctl::runtime
