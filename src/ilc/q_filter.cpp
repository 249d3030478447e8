#include "fesctl/ilc/q_filter.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fesctl::ilc {

DigitalFilter butterworth_lowpass(int order, double cutoff_hz, double sample_rate_hz) {
  if (order < 1 || order > 12)
    throw std::invalid_argument("butterworth_lowpass: order must be in [1, 12], got " +
                                std::to_string(order));
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz))
    throw std::invalid_argument("butterworth_lowpass: sample_rate_hz must be > 0, got " +
                                std::to_string(sample_rate_hz));
  if (!(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * sample_rate_hz))
    throw std::invalid_argument("butterworth_lowpass: cutoff_hz must be in (0, " +
                                std::to_string(0.5 * sample_rate_hz) + "), got " +
                                std::to_string(cutoff_hz));
  using C = std::complex<double>;
  // Pre-warped analog cutoff for the bilinear map s = (1 - q^-1)/(1 + q^-1).
  const double omega = std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  std::vector<C> a_c{C(1.0)};
  for (int k = 1; k <= order; ++k) {
    const double theta = std::numbers::pi * (2.0 * k + order - 1.0) / (2.0 * order);
    const C s_pole = omega * std::polar(1.0, theta);
    const C z_pole = (1.0 + s_pole) / (1.0 - s_pole);
    // a(q^-1) *= (1 - z_pole q^-1)
    std::vector<C> next(a_c.size() + 1, C(0.0));
    for (std::size_t i = 0; i < a_c.size(); ++i) {
      next[i] += a_c[i];
      next[i + 1] -= z_pole * a_c[i];
    }
    a_c = std::move(next);
  }
  DigitalFilter f;
  f.a.resize(a_c.size());
  for (std::size_t i = 0; i < a_c.size(); ++i) f.a[i] = a_c[i].real();
  // b = g (1 + q^-1)^order with g chosen for unit DC gain.
  f.b.assign(static_cast<std::size_t>(order) + 1, 0.0);
  f.b[0] = 1.0;
  for (int k = 1; k <= order; ++k)
    for (int i = k; i >= 1; --i) f.b[static_cast<std::size_t>(i)] += f.b[static_cast<std::size_t>(i - 1)];
  double a_sum = 0.0;
  for (double c : f.a) a_sum += c;
  const double gain = a_sum / std::pow(2.0, order);
  for (double& c : f.b) c *= gain;
  return f;
}

std::vector<double> impulse_response(const DigitalFilter& filter, int count) {
  if (filter.a.empty() || filter.a[0] == 0.0)
    throw std::invalid_argument("impulse_response: a[0] must be non-zero");
  std::vector<double> h(static_cast<std::size_t>(std::max(count, 0)), 0.0);
  for (std::size_t k = 0; k < h.size(); ++k) {
    double acc = k < filter.b.size() ? filter.b[k] : 0.0;
    for (std::size_t i = 1; i < filter.a.size() && i <= k; ++i) acc -= filter.a[i] * h[k - i];
    h[k] = acc / filter.a[0];
  }
  return h;
}

std::vector<double> zero_phase_impulse_response(const DigitalFilter& filter, int max_lag) {
  if (max_lag < 0)
    throw std::invalid_argument("zero_phase_impulse_response: max_lag must be >= 0, got " +
                                std::to_string(max_lag));
  // Grow the causal response until its tail is negligible (stable filters decay).
  int count = 256;
  std::vector<double> h;
  for (;; count *= 2) {
    h = impulse_response(filter, count + max_lag);
    double peak = 0.0, tail = 0.0;
    for (int k = 0; k < count; ++k) peak = std::max(peak, std::abs(h[static_cast<std::size_t>(k)]));
    for (int k = count - 16; k < count; ++k) tail = std::max(tail, std::abs(h[static_cast<std::size_t>(k)]));
    if (tail <= 1e-15 * peak) break;
    if (count > (1 << 22))
      throw std::invalid_argument("zero_phase_impulse_response: the filter does not decay");
  }
  std::vector<double> q(static_cast<std::size_t>(max_lag) + 1, 0.0);
  for (int d = 0; d <= max_lag; ++d) {
    double acc = 0.0;
    for (int k = 0; k < count; ++k)
      acc += h[static_cast<std::size_t>(k)] * h[static_cast<std::size_t>(k + d)];
    q[static_cast<std::size_t>(d)] = acc;
  }
  return q;
}

void QFilterOptions::validate() const {
  if (order < 1 || order > 12)
    throw std::invalid_argument("QFilterOptions.order must be in [1, 12], got " +
                                std::to_string(order));
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz))
    throw std::invalid_argument("QFilterOptions.sample_rate_hz must be > 0, got " +
                                std::to_string(sample_rate_hz));
  if (!(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * sample_rate_hz))
    throw std::invalid_argument("QFilterOptions.cutoff_hz must be in (0, sample_rate_hz/2), got " +
                                std::to_string(cutoff_hz));
}

Eigen::MatrixXd identity_q_filter(int pass_length) {
  if (pass_length < 1)
    throw std::invalid_argument("identity_q_filter: pass_length must be >= 1, got " +
                                std::to_string(pass_length));
  return Eigen::MatrixXd::Identity(pass_length, pass_length);
}

Eigen::MatrixXd zero_phase_q_filter(int pass_length, const QFilterOptions& options) {
  options.validate();
  if (pass_length < 1)
    throw std::invalid_argument("zero_phase_q_filter: pass_length must be >= 1, got " +
                                std::to_string(pass_length));
  const DigitalFilter bw =
      butterworth_lowpass(options.order, options.cutoff_hz, options.sample_rate_hz);
  const std::vector<double> q = zero_phase_impulse_response(bw, pass_length - 1);
  Eigen::MatrixXd Q(pass_length, pass_length);
  for (int i = 0; i < pass_length; ++i)
    for (int l = 0; l < pass_length; ++l)
      Q(i, l) = q[static_cast<std::size_t>(std::abs(i - l))];
  if (options.edge == QEdge::row_normalised) {
    for (int i = 0; i < pass_length; ++i) Q.row(i) /= Q.row(i).sum();
  }
  return Q;
}

}  // namespace fesctl::ilc
