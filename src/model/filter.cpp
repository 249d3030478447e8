#include "fesctl/model/filter.hpp"

#include <algorithm>
#include <stdexcept>

namespace fesctl::model {

StreamingFilter::StreamingFilter(const Polynomial& numerator, const Polynomial& denominator) {
  const double m0 = denominator[0];
  if (m0 == 0.0) {
    throw std::invalid_argument("StreamingFilter: denominator " + denominator.to_string() +
                                " has m_0 = 0 (not causal)");
  }
  const int nn = std::max(numerator.degree(), 0);
  const int nm = std::max(denominator.degree(), 0);
  const int n = std::max(nn, nm);
  b_.assign(static_cast<std::size_t>(n) + 1, 0.0);
  a_.assign(static_cast<std::size_t>(n) + 1, 0.0);
  for (int i = 0; i <= nn; ++i) b_[static_cast<std::size_t>(i)] = numerator[i] / m0;
  for (int i = 0; i <= nm; ++i) a_[static_cast<std::size_t>(i)] = denominator[i] / m0;
  a_[0] = 1.0;
  z_.assign(static_cast<std::size_t>(n), 0.0);
}

double StreamingFilter::step(double x) noexcept {
  const std::size_t n = z_.size();
  if (n == 0) return b_[0] * x;
  const double y = b_[0] * x + z_[0];
  for (std::size_t i = 0; i + 1 < n; ++i) z_[i] = z_[i + 1] + b_[i + 1] * x - a_[i + 1] * y;
  z_[n - 1] = b_[n] * x - a_[n] * y;
  return y;
}

void StreamingFilter::reset() noexcept { std::fill(z_.begin(), z_.end(), 0.0); }

void StreamingFilter::set_history(std::span<const double> past_inputs,
                                  std::span<const double> past_outputs) noexcept {
  // z_i = sum_{k=i+1}^{n} b_k x(i-k) - a_k y(i-k), with x(-j) = past_inputs[j-1].
  const std::size_t n = z_.size();
  for (std::size_t i = 0; i < n; ++i) {
    double acc = 0.0;
    for (std::size_t k = i + 1; k <= n; ++k) {
      const std::size_t back = k - i - 1;  // index of x(i-k) = x(-(k-i))
      if (back < past_inputs.size()) acc += b_[k] * past_inputs[back];
      if (back < past_outputs.size()) acc -= a_[k] * past_outputs[back];
    }
    z_[i] = acc;
  }
}

bool StreamingFilter::set_steady_state(double x0) noexcept {
  double num = 0.0, den = 0.0;
  for (double v : b_) num += v;
  for (double v : a_) den += v;
  if (den == 0.0) return false;
  const double y0 = num / den * x0;
  const std::size_t n = z_.size();
  for (std::size_t i = 0; i < n; ++i) {
    double acc = 0.0;
    for (std::size_t k = i + 1; k <= n; ++k) acc += b_[k] * x0 - a_[k] * y0;
    z_[i] = acc;
  }
  return true;
}

std::vector<double> filter(const Polynomial& numerator, const Polynomial& denominator,
                           const std::vector<double>& x, const FilterHistory& history) {
  StreamingFilter f(numerator, denominator);
  f.set_history(history.past_inputs, history.past_outputs);
  std::vector<double> y(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) y[k] = f.step(x[k]);
  return y;
}

}  // namespace fesctl::model
