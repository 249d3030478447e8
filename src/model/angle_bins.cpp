#include "fesctl/model/angle_bins.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fesctl::model {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
double wrapped(double a) {
  const double w = std::fmod(a, kTwoPi);
  return w < 0.0 ? w + kTwoPi : w;
}
}  // namespace

AngleBins bin_by_angle(std::span<const double> angle_rad, std::span<const double> y, int bins) {
  if (bins < 1) throw std::invalid_argument("angle bins = " + std::to_string(bins) + " must be >= 1");
  if (angle_rad.size() != y.size())
    throw std::invalid_argument("angle bins: " + std::to_string(angle_rad.size()) + " angles but " +
                                std::to_string(y.size()) + " values");
  const auto n = static_cast<std::size_t>(bins);
  const double width = kTwoPi / bins;
  AngleBins out;
  out.centre_rad.resize(n);
  out.mean.assign(n, 0.0);
  out.std_dev.assign(n, 0.0);
  out.count.assign(n, 0);
  std::vector<double> sum_sq(n, 0.0);
  std::vector<std::size_t> bin_of(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (!std::isfinite(angle_rad[k]) || !std::isfinite(y[k]))
      throw std::invalid_argument("angle bins: sample " + std::to_string(k) + " is not finite");
    const auto b = std::min(n - 1, static_cast<std::size_t>(wrapped(angle_rad[k]) / width));
    bin_of[k] = b;
    out.mean[b] += y[k];
    ++out.count[b];
  }
  for (std::size_t b = 0; b < n; ++b) {
    out.centre_rad[b] = (static_cast<double>(b) + 0.5) * width;
    if (out.count[b] == 0)
      throw std::invalid_argument("angle bins: bin " + std::to_string(b) + " of " + std::to_string(bins) +
                                  " holds no sample (too many bins for the record)");
    out.mean[b] /= static_cast<double>(out.count[b]);
  }
  // two passes: deviations from the bin mean (no cancellation of large sums of squares)
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double d = y[k] - out.mean[bin_of[k]];
    sum_sq[bin_of[k]] += d * d;
  }
  for (std::size_t b = 0; b < n; ++b)
    if (out.count[b] > 1) out.std_dev[b] = std::sqrt(sum_sq[b] / static_cast<double>(out.count[b] - 1));
  return out;
}

double revolutions_covered(std::span<const double> angle_rad) {
  double unwrapped = 0.0, lo = 0.0, hi = 0.0;
  for (std::size_t k = 1; k < angle_rad.size(); ++k) {
    double step = std::remainder(angle_rad[k] - angle_rad[k - 1], kTwoPi);  // in [-pi, pi]
    if (!std::isfinite(step)) step = 0.0;
    unwrapped += step;
    lo = std::min(lo, unwrapped);
    hi = std::max(hi, unwrapped);
  }
  return (hi - lo) / kTwoPi;
}

}  // namespace fesctl::model
