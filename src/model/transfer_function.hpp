#pragma once
// Discrete plant models  x(k) = q^-nk B(q^-1)/A(q^-1) u(k)  (thesis (2.1)-(2.3)),
// A monic (a_0 = 1), with the sample time Ts_s carried along (architecture.md).
#include <vector>

#include "fesctl/poly/polynomial.hpp"

namespace fesctl::model {

using poly::Complex;
using poly::Polynomial;

class TransferFunction {
 public:
  /// Throws std::invalid_argument naming the value when Ts_s <= 0 or not finite, nk < 0,
  /// den(0) == 0, or num/den hold NaN. den is normalised to a_0 = 1 (num scaled too).
  TransferFunction(Polynomial num_B, Polynomial den_A, int nk, double Ts_s);

  const Polynomial& B() const { return B_; }
  const Polynomial& A() const { return A_; }
  int nk() const { return nk_; }
  double Ts_s() const { return Ts_s_; }
  /// q^-nk B: the numerator with the delay included.
  Polynomial delayed_numerator() const;

  /// G(e^{j omega Ts}).
  Complex frequency_response(double omega_rad_s) const;
  /// B(1)/A(1); throws when A(1) == 0 (integrating plant).
  double dc_gain() const;
  /// z-plane poles (roots of A) and finite zeros (roots of B).
  std::vector<Complex> poles() const;
  std::vector<Complex> zeros() const;
  bool is_stable() const;

  /// Response to u from zero initial conditions.
  std::vector<double> simulate(const std::vector<double>& u) const;
  /// Unit step response, n samples (k = 0..n-1).
  std::vector<double> step_response(int n) const;
  /// Impulse response (Markov parameters h_0..h_{n-1}); h_k = 0 for k < nk.
  std::vector<double> impulse_response(int n) const;

 private:
  Polynomial B_;
  Polynomial A_;
  int nk_;
  double Ts_s_;
};

}  // namespace fesctl::model
