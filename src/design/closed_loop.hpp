#pragma once
// Analysis of an RST loop around a plant (Schauer thesis §2.3.2, (2.9)-(2.22)).
//
// With P = A R + q^-nk B S (the characteristic polynomial of the loop as implemented; for a
// design without plug-in it equals A_cl A_t up to scaling, with plug-in (2.64)):
//   S  = A R / P           output sensitivity, d -> y                       (2.9), (2.64)
//   T  = q^-nk B S / P     complementary sensitivity, d -> x                (2.11), (2.65)
//   W  = A S / P           d -> u (magnitude; u = -W d)                      (2.10)
//   Sv = q^-nk B R / P     input disturbance v -> y                          (2.9)
//   Wv = A R / P           v -> plant input u + v                            (2.10)
//   Tr = q^-nk B T / P     reference -> y
//   L  = q^-nk B S / (A R) loop transfer function                           (2.15)
// Margins (2.16)-(2.20): gain margin 1/|L(w180)| (the smallest over all phase crossovers),
// phase margin pi + arg L(w_gc) wrapped into (-180, 180] deg (smallest over all gain
// crossovers; negative when L(w_gc) lies in the upper half plane, i.e. |phi_m| of phase lead
// reaches -1), delay margin min over w_gc of ((pi + arg L) mod 2 pi)/w_gc — the extra delay that
// brings L onto -1 — and s_m = max |S| (design goal s_m < 2, giving g_m >= 2, phi_m >= 29 deg).
#include <optional>
#include <span>
#include <vector>

#include "fesctl/design/rst_polynomials.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace fesctl::design {

struct FrequencyPoint {
  double w_rad_s = 0.0;
  poly::Complex S, T, W, Sv, Wv, Tr, L;
};

struct Margins {
  double gain = 0.0;  ///< +inf when the phase never crosses -180 deg
  double w_phase_crossover_rad_s = 0.0;
  double phase_deg = 0.0;  ///< +inf when |L| never crosses 1
  double w_gain_crossover_rad_s = 0.0;
  double delay_s = 0.0;
  double max_sensitivity = 0.0;  ///< s_m = max |S|
  double w_max_sensitivity_rad_s = 0.0;
  /// The loop stays stable for every plant-gain factor k in (gain_lower, gain_upper), the
  /// interval around k = 1 from the Nyquist criterion with the open-loop unstable poles
  /// counted (gain_interval()); gain_lower = 0 and gain_upper = +inf when unbounded. Both
  /// are NaN when the loop is not stable at k = 1. With an open-loop unstable plant
  /// gain_lower > 0: lowering the gain destabilises the loop too.
  double gain_lower = 0.0;
  double gain_upper = 0.0;
  int open_loop_unstable_poles = 0;  ///< roots of A R outside the unit circle
};

/// The stable interval of plant-gain factors around 1 (Margins::gain_lower, gain_upper).
struct GainInterval {
  double lower = 0.0;
  double upper = 0.0;
  int open_loop_unstable_poles = 0;
  bool stable_at_unity = false;
};

/// Reference step metrics as MATLAB's stepinfo (model::step_info): rise time 10-90 %,
/// overshoot, settling time into a 2 % band; NaN for an unstable loop.
struct StepMetrics {
  double final_value = 0.0;
  double rise_time_s = 0.0;
  double overshoot_pct = 0.0;
  double settling_time_s = 0.0;
};

class ClosedLoop {
 public:
  ClosedLoop(const model::TransferFunction& plant, const RstPolynomials& rst);

  const poly::Polynomial& characteristic() const { return P_; }
  std::vector<poly::Complex> poles() const;
  bool stable() const;

  FrequencyPoint at(double w_rad_s) const;
  /// Margins over [1e-5 pi/Ts, pi/Ts] from the crossings themselves (closed_loop_margins.cpp):
  /// log|L|, sin(arg L) and d log|S|/dw with their slopes on a coarse grid (16 per decade),
  /// a cell subdivided where the cubic through the values and slopes could hide a pair of
  /// crossings, each crossing solved by Newton's method inside its bracket to full precision.
  /// The same numbers as margins(2000) at a tenth of the evaluations, no heap allocation; a
  /// loop of degree above 64 falls back to margins(2000).
  Margins margins() const;
  /// The same margins on a logarithmic grid of grid_points frequencies in [1e-5 pi/Ts, pi/Ts],
  /// crossings refined by bisection and the peak of |S| by golden-section search (the second
  /// method the exact one is tested against; kept for loops of high degree).
  Margins margins(int grid_points) const;
  /// Nyquist criterion (argument principle on the contour |z| = 1 + 1e-7, so that poles of A R
  /// on the unit circle count as stable): the loop with q^-nk B scaled by k is stable iff
  /// 1 + k L winds around 0 counterclockwise as often as A R has roots outside the contour,
  /// i.e. iff A R + k q^-nk B S has none there. The winding changes only where -1/k crosses
  /// L's negative real axis, so the gains 1/|L(w180)| split k > 0 into intervals, each tested
  /// once. Here the crossings are those of margins() (with theta = 0 and pi), each interval is
  /// tested by the Schur-Cohn recursion on A R + k q^-nk B S and the unstable open-loop poles
  /// are counted by the same recursion (no heap allocation).
  GainInterval gain_interval() const;
  /// The same interval with the crossings and the winding from a grid of grid_points
  /// angles in [0, pi] (the second method).
  GainInterval gain_interval(int grid_points) const;
  /// Reference step response y (n samples) and its metrics (horizon from the slowest pole,
  /// at most max_samples).
  std::vector<double> reference_step_response(int n) const;
  StepMetrics reference_step(int max_samples = 200000) const;
  /// The same metrics from closed-loop poles already computed (poles(), as analyze() has them).
  StepMetrics reference_step(const std::vector<poly::Complex>& closed_loop_poles,
                             int max_samples = 200000) const;
  /// y for an output disturbance sequence d (S filter).
  std::vector<double> output_response_to_disturbance(const std::vector<double>& d) const;

 private:
  poly::Complex loop(double w_rad_s) const;
  /// L = B S / (A R) at z = radius e^{j theta} (q^-1 = e^{-j theta} / radius): the unit circle
  /// for crossing gains, radius 1 + 1e-7 for the winding.
  poly::Complex loop_on_circle(double theta, double radius) const;
  /// gain_interval() from the angles in (0, pi) where L crosses the real axis on the unit circle.
  GainInterval gain_interval_from_crossings(std::span<const double> theta) const;
  /// The crossings of margins() (closed_loop_margins.cpp); false when the loop is too large.
  struct Crossings;
  bool find_crossings(Crossings& out) const;
  double Ts_s_;
  poly::Polynomial A_, Bd_, R_, S_, T_, P_;
  poly::Polynomial AR_, BS_;  ///< L's denominator and numerator
};

/// Margins (2.16)-(2.20) of the loop L = q^-nk B/A closed by unity negative feedback
/// (R = S = T = 1): ClosedLoop::margins of that loop, for `fesctl model margins`.
Margins unity_feedback_margins(const model::TransferFunction& loop);
/// The same on the grid of ClosedLoop::margins(grid_points).
Margins unity_feedback_margins(const model::TransferFunction& loop, int grid_points);

}  // namespace fesctl::design
