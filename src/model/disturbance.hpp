#pragma once
// Disturbance (internal-model) polynomials of thesis Table 2.2: D(q^-1) d(k) = 0 for the
// signal class, so a controller factor D absorbs the disturbance (internal model
// principle, thesis (2.27)-(2.28)).
#include "fesctl/poly/polynomial.hpp"

namespace fesctl::model {

/// d(k) = a: 1 - q^-1.
poly::Polynomial constant_disturbance();
/// d(k) = a + b k: (1 - q^-1)^2.
poly::Polynomial ramp_disturbance();
/// d(k) = a + b k + c k^2: (1 - q^-1)^3.
poly::Polynomial parabola_disturbance();
/// d(k) = a sin(omega k Ts + b): 1 - 2 cos(omega Ts) q^-1 + q^-2 (normalised frequency
/// omega Ts, Table 2.2 note). Throws when omega_rad_s < 0 or Ts_s <= 0.
poly::Polynomial sinusoid_disturbance(double omega_rad_s, double Ts_s);
/// d(k) = d(k - N): 1 - q^-N (repetitive control, N >= 1).
poly::Polynomial periodic_disturbance(int N);

}  // namespace fesctl::model
