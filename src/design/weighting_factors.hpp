#pragma once
// Internal-model and weighting factors for R̄_d and S̄_d (Schauer thesis Table 2.2, §2.3.4).
//
//   integrator          1 - q^-1                    rejects constants            (2.27)
//   nyquist             1 + q^-1                    zero at the Nyquist frequency (§5.7, §6.4)
//   sinusoid(w)         1 - 2 cos(w Ts) q^-1 + q^-2 absorbs a sin(w t)           (2.28)
//   period(N)           1 - q^-N                    absorbs any N-periodic signal (2.57)
//
// A factor in R̄_d makes |S| = 0 at its frequencies (the disturbance is rejected at the
// output); a factor in S̄_d makes |W| = 0 and |S| = 1 there (the disturbance passes to the
// output but does not excite the control signal), Schauer et al., at 2002 §3.3.
#include <string>
#include <vector>

#include "fesctl/poly/polynomial.hpp"

namespace fesctl::design {

struct WeightingFactor {
  enum class Kind { integrator, nyquist, sinusoid, period, coefficients };
  Kind kind = Kind::coefficients;
  double omega_rad_s = 0.0;           ///< sinusoid
  int period_samples = 0;             ///< period
  std::vector<double> coefficients{1.0};  ///< coefficients, lowest power of q^-1 first

  static WeightingFactor integrator();
  static WeightingFactor nyquist();
  static WeightingFactor sinusoid(double omega_rad_s);
  static WeightingFactor period(int period_samples);
  static WeightingFactor given(std::vector<double> coefficients_lowest_first);

  /// Throws std::invalid_argument naming the value (omega outside (0, pi/Ts), N < 1, empty
  /// or non-finite coefficients, c_0 == 0).
  void validate(double Ts_s) const;
  poly::Polynomial polynomial(double Ts_s) const;
  std::string describe() const;
};

/// Product of the factors (1 for an empty list).
poly::Polynomial product(const std::vector<WeightingFactor>& factors, double Ts_s);

}  // namespace fesctl::design
