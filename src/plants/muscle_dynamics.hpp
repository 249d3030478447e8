#pragma once
// Muscle activation and fatigue laws shared by the virtual patients (cyclist, knee):
//   activation  a' = (u - a) / t_act  when u > a,  (u - a) / t_rel  otherwise,
//               discretised exactly over a step h with the factors 1 - exp(-h / t);
//   fitness     f' = -(f - f_min) a / T_fat + (1 - f)(1 - a) / T_rec
//               (fatigues while active, recovers while at rest; Riener-type first order).
// Plain inline functions: the real-time integrators call them per step (no allocation).
#include <cmath>

namespace fesctl::plants {

/// 1 - exp(-h / time_constant): the exact first-order update factor over a step h.
inline double first_order_factor(double h_s, double time_constant_s) noexcept {
  return 1.0 - std::exp(-h_s / time_constant_s);
}

/// Activation after one step with excitation u held: rise_factor when u > a, else fall_factor.
inline double activation_update(double activation, double excitation, double rise_factor,
                                double fall_factor) noexcept {
  return activation + (excitation - activation) * (excitation > activation ? rise_factor : fall_factor);
}

/// df/dt of the fitness at activation a.
inline double fitness_rate(double fitness, double activation, double fatigue_time_constant_s,
                           double recovery_time_constant_s, double min_fitness) noexcept {
  return -(fitness - min_fitness) * activation / fatigue_time_constant_s +
         (1.0 - fitness) * (1.0 - activation) / recovery_time_constant_s;
}

}  // namespace fesctl::plants
