#include "fesctl/sessions/isotonic_metrics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::sessions {

std::vector<double> centred_moving_average(std::span<const double> y, int n) {
  if (n < 1 || n % 2 == 0) throw std::invalid_argument(fmt::format("moving average length {} must be odd and >= 1", n));
  const std::ptrdiff_t half = n / 2;
  const std::ptrdiff_t size = static_cast<std::ptrdiff_t>(y.size());
  std::vector<double> out(y.size());
  for (std::ptrdiff_t k = 0; k < size; ++k) {
    const std::ptrdiff_t h = std::min({half, k, size - 1 - k});
    double s = 0.0;
    for (std::ptrdiff_t j = k - h; j <= k + h; ++j) s += y[j];
    out[k] = s / static_cast<double>(2 * h + 1);
  }
  return out;
}

std::size_t index_at(std::span<const double> t_s, double t) {
  return static_cast<std::size_t>(std::lower_bound(t_s.begin(), t_s.end(), t - 1e-9) - t_s.begin());
}

double rise_time_10_90(std::span<const double> t_s, std::span<const double> y, double t_step_s,
                       double y0, double y1, double t_end_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (y1 == y0) return nan;
  const double dir = y1 > y0 ? 1.0 : -1.0;
  const double lo = y0 + 0.1 * (y1 - y0), hi = y0 + 0.9 * (y1 - y0);
  const auto crossing = [&](std::size_t k, double level) {
    if (k == 0 || y[k] == y[k - 1]) return t_s[k];
    const double f = std::clamp((level - y[k - 1]) / (y[k] - y[k - 1]), 0.0, 1.0);
    return t_s[k - 1] + (t_s[k] - t_s[k - 1]) * f;  // linear interpolation
  };
  const std::size_t first = index_at(t_s, t_step_s);
  // Already past the 10 % level when the step comes (the previous level was never
  // reached): no rise time can be measured.
  if (first >= y.size() || dir * (y[first] - lo) >= 0.0) return nan;
  double t10 = nan;
  for (std::size_t k = first; k < y.size() && t_s[k] <= t_end_s; ++k) {
    if (std::isnan(t10) && dir * (y[k] - lo) >= 0.0) t10 = crossing(k, lo);
    if (!std::isnan(t10) && dir * (y[k] - hi) >= 0.0) return crossing(k, hi) - t10;
  }
  return nan;
}

double crank_harmonic_amplitude(std::span<const double> t_s, std::span<const double> angle_rad,
                                std::span<const double> y, std::size_t first, std::size_t last,
                                int harmonic) {
  if (harmonic < 1) throw std::invalid_argument(fmt::format("harmonic {} must be >= 1", harmonic));
  const double h = static_cast<double>(harmonic);
  last = std::min({last, y.size(), angle_rad.size(), t_s.size()});
  if (last < first + 8) {
    throw std::invalid_argument(fmt::format("ripple window [{}, {}) holds fewer than 8 samples", first, last));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(last - first);
  Eigen::MatrixXd Phi(n, 4);
  Eigen::VectorXd Y(n);
  const double t0 = t_s[first];
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t k = first + static_cast<std::size_t>(i);
    Phi(i, 0) = 1.0;
    Phi(i, 1) = t_s[k] - t0;
    Phi(i, 2) = std::cos(h * angle_rad[k]);
    Phi(i, 3) = std::sin(h * angle_rad[k]);
    Y(i) = y[k];
  }
  const Eigen::VectorXd c = Phi.colPivHouseholderQr().solve(Y);
  return std::hypot(c(2), c(3));
}

std::vector<double> remove_crank_ripple(std::span<const double> angle_rad, std::span<const double> y,
                                        int window, int harmonics, double transient_change) {
  if (harmonics < 1) throw std::invalid_argument(fmt::format("harmonics = {} must be >= 1", harmonics));
  const std::size_t n = std::min(angle_rad.size(), y.size());
  std::vector<double> out(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
  if (n < static_cast<std::size_t>(4 * harmonics + 8)) return out;
  Eigen::MatrixXd Phi(static_cast<Eigen::Index>(n), 2 * harmonics);
  for (std::size_t k = 0; k < n; ++k) {
    for (int h = 1; h <= harmonics; ++h) {
      Phi(static_cast<Eigen::Index>(k), 2 * h - 2) = std::cos(h * angle_rad[k]);
      Phi(static_cast<Eigen::Index>(k), 2 * h - 1) = std::sin(h * angle_rad[k]);
    }
  }
  // The slow part is estimated by a moving average of y minus the current ripple estimate;
  // a few rounds remove the bias from the average's leakage of the ripple. Samples where
  // the slow part moves by more than transient_change within a window (steps) are left
  // out of the fit: there the average's error would look like ripple.
  Eigen::VectorXd ripple = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  std::vector<double> deripple(n);
  const std::ptrdiff_t half = window / 2;
  for (int round = 0; round < 4; ++round) {
    for (std::size_t k = 0; k < n; ++k) deripple[k] = y[k] - ripple(static_cast<Eigen::Index>(k));
    const std::vector<double> base = centred_moving_average(deripple, window);
    std::vector<Eigen::Index> rows;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t lo = k >= static_cast<std::size_t>(half) ? k - half : 0;
      const std::size_t hi = std::min(n - 1, k + static_cast<std::size_t>(half));
      if (std::abs(base[hi] - base[lo]) <= transient_change) rows.push_back(static_cast<Eigen::Index>(k));
    }
    if (rows.size() < static_cast<std::size_t>(4 * harmonics + 8)) break;
    Eigen::MatrixXd P(static_cast<Eigen::Index>(rows.size()), 2 * harmonics);
    Eigen::VectorXd r(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      P.row(static_cast<Eigen::Index>(i)) = Phi.row(rows[i]);
      r(static_cast<Eigen::Index>(i)) = y[static_cast<std::size_t>(rows[i])] - base[static_cast<std::size_t>(rows[i])];
    }
    const Eigen::VectorXd c = P.colPivHouseholderQr().solve(r);
    ripple = Phi * c;
  }
  for (std::size_t k = 0; k < n; ++k) out[k] = y[k] - ripple(static_cast<Eigen::Index>(k));
  return out;
}

double rms_difference(std::span<const double> a, std::span<const double> b, std::size_t first,
                      std::size_t last) {
  last = std::min({last, a.size(), b.size()});
  if (last <= first) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (std::size_t k = first; k < last; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(last - first));
}

}  // namespace fesctl::sessions
