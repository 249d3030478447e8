#include "fesctl/runtime/loop_interfaces.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::runtime {

SequenceCommand::SequenceCommand(std::vector<double> pulse_width_us, double controller_period_s)
    : w_us_(std::move(pulse_width_us)), period_s_(controller_period_s) {
  if (w_us_.empty()) throw std::invalid_argument("SequenceCommand: empty sequence");
  if (!(period_s_ > 0.0)) {
    throw std::invalid_argument(
        fmt::format("SequenceCommand: controller_period_s = {} must be > 0", period_s_));
  }
}

double SequenceCommand::pulse_width_us(const CommandInputs& in) noexcept {
  const double k = std::floor(in.t_s / period_s_ + 1e-9);
  if (k <= 0.0) return w_us_.front();
  if (k >= static_cast<double>(w_us_.size() - 1)) return w_us_.back();
  return w_us_[static_cast<std::size_t>(k)];
}

}  // namespace fesctl::runtime
