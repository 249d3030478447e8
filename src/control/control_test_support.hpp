#pragma once
// Shared by rst_test.cpp and repetitive_rst_test.cpp: the plant their loops close around
// (independent of the controllers under test) and the thesis §5.7 motor cadence design.
#include <cstddef>
#include <vector>

#include "fesctl/design/design.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace fesctl::control::test {

/// The motor cadence model (5.34) at Ts = 20 ms (thesis §5.7).
inline model::TransferFunction motor_cadence_model() {
  return model::TransferFunction(poly::Polynomial{0.3217}, poly::Polynomial{1.0, -0.4576}, 3, 0.02);
}
/// The motor cadence controller with the plug-in of period N (k_r = 0.2, Q = fir3), as in
/// examples/design/motor_cadence_repetitive.toml but without the duty-cycle limits.
inline design::DesignSpec motor_cadence_spec(int N) {
  design::DesignSpec s;
  s.method = design::Method::pole_placement;
  s.Sd = {design::WeightingFactor::nyquist()};
  s.separation = design::Separation::incomplete;
  s.reference_rise_time_s = 0.10;
  s.observer_rise_time_s = 0.08;
  s.repetitive = design::RepetitiveSpec{};
  s.repetitive->period_samples = N;
  s.repetitive->gain = 0.2;
  s.repetitive->q_filter = design::QFilter::fir3;
  return s;
}

/// A y = q^-nk B u stepped sample by sample.

class Plant {
 public:
  explicit Plant(const model::TransferFunction& g)
      : a_(g.A().coefficient_vector()),
        b_(g.delayed_numerator().coefficient_vector()),
        y_(a_.size(), 0.0),
        u_(b_.size(), 0.0) {}
  /// Output at k from outputs up to k-1 and inputs up to k-1 (nk >= 1).
  double output() const {
    double y = 0.0;
    for (std::size_t i = 1; i < a_.size(); ++i) y -= a_[i] * y_[i - 1];
    for (std::size_t i = 1; i < b_.size(); ++i) y += b_[i] * u_[i - 1];
    return y;
  }
  /// Shifts y(k) and u(k) into the histories.
  void advance(double y_now, double u_now) {
    for (std::size_t i = y_.size() - 1; i > 0; --i) y_[i] = y_[i - 1];
    y_[0] = y_now;
    for (std::size_t i = u_.size() - 1; i > 0; --i) u_[i] = u_[i - 1];
    u_[0] = u_now;
  }

 private:
  std::vector<double> a_, b_, y_, u_;
};

}  // namespace fesctl::control::test
