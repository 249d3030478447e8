#pragma once
// The published designs used by several test files.
#include "fesctl/design/design.hpp"

namespace fesctl::design::testing {

/// Schauer et al., at 2002 Tabelle 2 / thesis Table 6.2: M1 = 0.0035 q^-3 / (1 - 0.985 q^-1), Ts = 50 ms.
inline model::TransferFunction m1_plant() {
  return model::TransferFunction(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
}
/// Schauer et al., at 2002 §3.3: LQG, R_d = Delta, S_d = D_s at 50 rpm = 5.24 rad/s, rho = 0.1,
/// t_obs = 1 s, t_rF = 2 s.
inline DesignSpec m1_spec() {
  DesignSpec s;
  s.method = Method::lqg;
  s.Rd = {WeightingFactor::integrator()};
  s.Sd = {WeightingFactor::sinusoid(5.24)};
  s.rho = 0.1;
  s.observer_rise_time_s = 1.0;
  s.reference_rise_time_s = 2.0;
  return s;
}
/// Thesis (5.34): motor cadence model 0.3217 q^-3 / (1 - 0.4576 q^-1), Ts = 20 ms.
inline model::TransferFunction motor_plant() {
  return model::TransferFunction(poly::Polynomial{0.3217}, poly::Polynomial{1.0, -0.4576}, 3, 0.02);
}
/// Thesis §5.7: pole placement, R̄_d = 1 - q^-1, S̄_d = 1 + q^-1, incomplete separation with
/// t_r^{A_r} = 0.10 s, t_r^{A_o} = 0.08 s; windup observer A_o.
inline DesignSpec motor_spec() {
  DesignSpec s;
  s.method = Method::pole_placement;
  s.Rd = {WeightingFactor::integrator()};
  s.Sd = {WeightingFactor::nyquist()};
  s.separation = Separation::incomplete;
  s.reference_rise_time_s = 0.10;
  s.observer_rise_time_s = 0.08;
  return s;
}
/// Schauer et al., IFAC 2000 (14): knee 0.0005534 q^-2 / (1 - 1.21 q^-1 + 0.41 q^-2), Ts = 100 ms.
inline model::TransferFunction knee_plant(double gain_factor = 1.0) {
  return model::TransferFunction(poly::Polynomial{0.0005534 * gain_factor}, poly::Polynomial{1.0, -1.21, 0.41}, 2,
                                 0.1);
}
/// Schauer et al., IFAC 2000 Table 1 (A+ = A, B+ = 1, integral action): C1 (t_rAm 1 s, t_rAo 0.9 s),
/// C2 (0.5 s, 0.4 s), C3 = C2 with k_p = 0.5.
inline DesignSpec knee_spec(int controller) {
  DesignSpec s;
  s.method = Method::pole_placement;
  s.Rd = {WeightingFactor::integrator()};
  s.cancel = Cancellation::poles;
  s.separation = Separation::complete;
  s.reference_rise_time_s = controller == 1 ? 1.0 : 0.5;
  s.closed_loop_rise_time_s = controller == 1 ? 0.9 : 0.4;
  s.gain_scale = controller == 3 ? 0.5 : 1.0;
  return s;
}

}  // namespace fesctl::design::testing
