#include "fesctl/ident/staircase.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::ident {

void StaircaseOptions::validate() const {
  if (!std::isfinite(start)) throw std::invalid_argument(fmt::format("staircase: start must be finite, got {}", start));
  if (!std::isfinite(step)) throw std::invalid_argument(fmt::format("staircase: step must be finite, got {}", step));
  if (levels < 1) throw std::invalid_argument(fmt::format("staircase: levels must be >= 1, got {}", levels));
  if (hold_samples < 1) {
    throw std::invalid_argument(fmt::format("staircase: hold_samples must be >= 1, got {}", hold_samples));
  }
  if (ramp_samples < 0 || ramp_samples > hold_samples) {
    throw std::invalid_argument(fmt::format("staircase: ramp_samples must be in 0..hold_samples ({}), got {}",
                                            hold_samples, ramp_samples));
  }
}

std::vector<double> staircase(const StaircaseOptions& o) {
  o.validate();
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(o.levels) * static_cast<std::size_t>(o.hold_samples));
  for (int i = 0; i < o.levels; ++i) {
    const double level = o.start + o.step * i;
    const double previous = i == 0 ? level : level - o.step;
    for (int k = 0; k < o.hold_samples; ++k) {
      if (k < o.ramp_samples) {
        out.push_back(previous + (level - previous) * (k + 1) / o.ramp_samples);
      } else {
        out.push_back(level);
      }
    }
  }
  return out;
}

std::vector<double> ramp(double from, double to, int samples) {
  if (samples < 2) throw std::invalid_argument(fmt::format("ramp: samples must be >= 2, got {}", samples));
  if (!std::isfinite(from) || !std::isfinite(to)) {
    throw std::invalid_argument(fmt::format("ramp: end points must be finite, got {} and {}", from, to));
  }
  std::vector<double> out(static_cast<std::size_t>(samples));
  for (int k = 0; k < samples; ++k) out[static_cast<std::size_t>(k)] = from + (to - from) * k / (samples - 1);
  return out;
}

}  // namespace fesctl::ident
