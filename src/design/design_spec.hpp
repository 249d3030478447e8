#pragma once
// What a 2-DOF polynomial design is asked to do (Schauer thesis §2.3.8, design steps 2-6).
//
// The plant is q^-nk B / A (model::TransferFunction). The controller is the RST law
//   R u = T r - S y                                                        (2.69)
// assembled from the weighting factors R_d = R̄_d B+, S_d = S̄_d A+ (2.23)-(2.24), the
// feedback polynomials R̄, S̄ (pole placement (2.29)-(2.41) or LQG (2.42)-(2.48)) and the
// pre-filter B_t/A_t of the reference model (2.49)-(2.54), see design.hpp.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fesctl/design/weighting_factors.hpp"

namespace fesctl::design {

enum class Method { pole_placement, lqg };
/// complete: Ā_cl from closed_loop_rise_time_s, reference model poles cancelled by the
/// pre-filter (2.53). incomplete: Ā_cl = A_r A_o, pre-filter (2.54) (pole placement only).
enum class Separation { complete, incomplete };
/// Which stable plant factors the controller cancels (§2.3.3): none; all stable poles
/// (A+ = stable part of A); all stable zeros (B+); or only the well-damped ones of both
/// (|z| < cancel_max_radius and damping >= cancel_min_damping).
enum class Cancellation { none, poles, zeros, well_damped };
/// Characteristic polynomial A_aw of the windup observer (2.76): observer = the thesis'
/// choices (A_o for pole placement with incomplete separation, Ā_cl with complete separation,
/// the spectral factor D_c for LQG); deadbeat = 1 (§6.4).
enum class AntiWindup { observer, deadbeat };
/// Robustness filter of the plug-in repetitive controller (2.66): unity Q = 1 or the
/// zero-phase FIR Q = (q + 2 + q^-1)/4 (Fig. 2.6).
enum class QFilter { unity, fir3 };

struct RepetitiveSpec {
  int period_samples = 0;       ///< N, e.g. floor(1/(cadence_rev_s Ts)) (5.33)
  double gain = 0.2;            ///< k_r in (0, 2) (2.61)
  QFilter q_filter = QFilter::unity;
  /// Zeros of B_p with |z| < this and damping >= min_damping form B_p+ (2.60).
  double cancel_max_radius = 0.9;
  double cancel_min_damping = 0.3;
  void validate() const;
};

struct DesignSpec {
  Method method = Method::lqg;
  std::vector<WeightingFactor> Rd{WeightingFactor::integrator()};  ///< R̄_d
  std::vector<WeightingFactor> Sd{};                               ///< S̄_d (empty = 1)
  Cancellation cancel = Cancellation::none;
  double cancel_max_radius = 0.9;
  double cancel_min_damping = 0.5;

  // LQG (2.42): J = E{(S_d y)^2 + rho (R_d u)^2}
  double rho = 0.1;
  /// t_r of C (LQG) or of A_o (pole placement, incomplete separation); 0 = dead beat.
  double observer_rise_time_s = 1.0;
  int observer_order = 2;
  /// t_r of the reference-model polynomial A_r (2.51).
  double reference_rise_time_s = 2.0;
  int reference_order = 2;
  /// t_r of Ā_cl (pole placement, complete separation).
  double closed_loop_rise_time_s = 1.0;
  int closed_loop_order = 2;
  Separation separation = Separation::complete;

  AntiWindup anti_windup = AntiWindup::observer;
  double u_min = -std::numeric_limits<double>::infinity();
  double u_max = std::numeric_limits<double>::infinity();
  /// k_p multiplying S and T (Schauer et al., IFAC 2000 Fig. 2): k_p < 1 buys gain margin for
  /// operating points with larger plant gain.
  double gain_scale = 1.0;

  /// Optional disturbance denominator D of the noise model (2.4); used to check (C2):
  /// every unstable factor of D must be a factor of R_d or B S_d.
  std::optional<std::vector<WeightingFactor>> disturbance;
  std::optional<RepetitiveSpec> repetitive;

  /// Throws std::invalid_argument whose message names the field and its value.
  void validate(double Ts_s) const;
};

std::string to_string(Method m);
std::string to_string(Separation s);
std::string to_string(Cancellation c);
std::string to_string(AntiWindup a);
std::string to_string(QFilter q);

}  // namespace fesctl::design
