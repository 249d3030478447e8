#include "fesctl/ident/dataset.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::ident {

namespace {
void check_finite(const std::vector<double>& x, const std::string& name) {
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!std::isfinite(x[k])) {
      throw std::invalid_argument(
          fmt::format("dataset: signal '{}' has the non-finite value {} at sample {}", name,
                      x[k], k));
    }
  }
}
}  // namespace

Dataset::Dataset(std::vector<double> u, std::vector<double> y, double Ts_s, SignalInfo input,
                 SignalInfo output)
    : u_(std::move(u)),
      y_(std::move(y)),
      Ts_s_(Ts_s),
      input_(std::move(input)),
      output_(std::move(output)) {
  if (!std::isfinite(Ts_s_) || Ts_s_ <= 0.0) {
    throw std::invalid_argument(
        fmt::format("dataset: Ts_s must be a positive finite number, got {}", Ts_s_));
  }
  if (u_.size() != y_.size()) {
    throw std::invalid_argument(fmt::format(
        "dataset: input '{}' has {} samples but output '{}' has {}", input_.name, u_.size(),
        output_.name, y_.size()));
  }
  if (u_.size() < 2) {
    throw std::invalid_argument(
        fmt::format("dataset: {} samples are too few (need at least 2)", u_.size()));
  }
  check_finite(u_, input_.name);
  check_finite(y_, output_.name);
}

Dataset Dataset::slice(std::size_t begin, std::size_t end) const {
  if (begin >= end || end > size()) {
    throw std::invalid_argument(fmt::format(
        "dataset: slice [{}, {}) is empty or exceeds the {} samples", begin, end, size()));
  }
  const auto b = static_cast<std::ptrdiff_t>(begin);
  const auto e = static_cast<std::ptrdiff_t>(end);
  return Dataset(std::vector<double>(u_.begin() + b, u_.begin() + e),
                 std::vector<double>(y_.begin() + b, y_.begin() + e), Ts_s_, input_, output_);
}

Dataset Dataset::without_transient(double seconds) const {
  if (!std::isfinite(seconds) || seconds < 0.0) {
    throw std::invalid_argument(
        fmt::format("dataset: transient length must be >= 0 s, got {}", seconds));
  }
  const auto drop = static_cast<std::size_t>(std::llround(seconds / Ts_s_));
  if (drop + 2 > size()) {
    throw std::invalid_argument(fmt::format(
        "dataset: cutting {} s ({} samples) leaves fewer than 2 of the {} samples", seconds,
        drop, size()));
  }
  return slice(drop, size());
}

std::pair<Dataset, Dataset> Dataset::split(double validation_fraction) const {
  if (!(validation_fraction > 0.0 && validation_fraction < 1.0)) {
    throw std::invalid_argument(fmt::format(
        "dataset: validation fraction must be in (0, 1), got {}", validation_fraction));
  }
  const auto n_val = static_cast<std::size_t>(
      std::llround(validation_fraction * static_cast<double>(size())));
  if (n_val < 2 || size() - n_val < 2) {
    throw std::invalid_argument(fmt::format(
        "dataset: validation fraction {} of {} samples leaves a part with fewer than 2",
        validation_fraction, size()));
  }
  const std::size_t n_est = size() - n_val;
  return {slice(0, n_est), slice(n_est, size())};
}

}  // namespace fesctl::ident
