#pragma once
// Filtering y = (N(q^-1)/M(q^-1)) x with initial conditions, batch and streaming.
//
//   m_0 y(k) = sum_{i=0}^{nn} n_i x(k-i) - sum_{i=1}^{nm} m_i y(k-i)        (thesis (2.1))
//
// realised in direct form II transposed with state z (size max(nn, nm)), so that the
// streaming step is O(n), allocation-free and exception-free after construction.
#include <span>
#include <vector>

#include "fesctl/poly/polynomial.hpp"

namespace fesctl::model {

using poly::Polynomial;

/// Past samples before k = 0: past_inputs = {x(-1), x(-2), ...},
/// past_outputs = {y(-1), y(-2), ...}; missing samples are 0.
struct FilterHistory {
  std::vector<double> past_inputs;
  std::vector<double> past_outputs;
};

/// A streaming IIR filter N/M. Construction validates (m_0 != 0, finite coefficients) and
/// allocates; step(), reset() and the state setters allocate nothing and never throw.
class StreamingFilter {
 public:
  StreamingFilter(const Polynomial& numerator, const Polynomial& denominator);

  /// One sample: returns y(k) for input x(k).
  double step(double x) noexcept;
  /// Zero state (y(k) = 0 for k < 0 and x(k) = 0 for k < 0).
  void reset() noexcept;
  /// State reproducing the given past samples (FilterHistory convention).
  void set_history(std::span<const double> past_inputs, std::span<const double> past_outputs) noexcept;
  /// State of a filter that has seen the constant input x0 for ever: output settles at
  /// N(1)/M(1) x0 from the first sample. Returns false (state unchanged) when M(1) == 0.
  bool set_steady_state(double x0) noexcept;

  /// Direct form II transposed state, z_0 is added to n_0 x(k) to form y(k).
  std::span<const double> state() const noexcept { return z_; }
  int order() const noexcept { return static_cast<int>(z_.size()); }

 private:
  std::vector<double> b_;  // n_i / m_0, padded to order + 1
  std::vector<double> a_;  // m_i / m_0, padded to order + 1 (a_0 = 1)
  std::vector<double> z_;
};

/// y = N/M x for x(0..n-1), starting from the given history (default: zero).
std::vector<double> filter(const Polynomial& numerator, const Polynomial& denominator,
                           const std::vector<double>& x, const FilterHistory& history = {});

}  // namespace fesctl::model
