#pragma once
// A piecewise-constant signal of time: the reference cadence of Test CT (steps between 40
// and 60 rpm, seed 000 Bild 10) and the trainer resistance of Test DR (Bild 11).
//
//   value(t) = initial                      for t <  t_1
//            = v_i                          for t_i <= t < t_{i+1}
#include <vector>

namespace fesctl::runtime {

struct Step {
  double t_s = 0.0;
  double value = 0.0;
};

class StepSchedule {
 public:
  /// A constant.
  explicit StepSchedule(double initial = 0.0);
  /// Steps must have finite values and strictly increasing, finite, non-negative times;
  /// throws std::invalid_argument naming the step index and value otherwise.
  StepSchedule(double initial, std::vector<Step> steps);

  /// The value at t_s; allocation-free and noexcept (binary search).
  double value_at(double t_s) const noexcept;
  double initial() const noexcept { return initial_; }
  const std::vector<Step>& steps() const noexcept { return steps_; }

 private:
  double initial_;
  std::vector<Step> steps_;
};

}  // namespace fesctl::runtime
