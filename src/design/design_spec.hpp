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

#include "fesctl/config/option.hpp"
#include "fesctl/design/weighting_factor_codec.hpp"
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
  /// Throws fesctl::InputError naming the field, its value and its bound.
  void validate() const;

  /// The [repetitive] table of a design file (config/option.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(period_samples)
                 .required()
                 .at_least(2)
                 .at_most(100000)
                 .in_unit("samples")
                 .doc("period N of the disturbance, e.g. floor(1/(cadence_rev_s Ts)) (5.33)"));
    a->Visit(FESCTL_NVP(gain).above(0).below(2).doc("learning gain k_r (2.61)"));
    a->Visit(FESCTL_NVP(q_filter)
                 .one_of({{"unity", QFilter::unity}, {"fir3", QFilter::fir3}})
                 .doc("robustness filter Q (2.66): 1 or (q + 2 + q^-1)/4"));
    a->Visit(FESCTL_NVP(cancel_max_radius).above(0).below(1).doc("zeros of B_p inside this radius ..."));
    a->Visit(FESCTL_NVP(cancel_min_damping).at_least(0).at_most(1).doc("... and this damping form B_p+ (2.60)"));
  }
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

  /// Throws fesctl::InputError (a std::invalid_argument) whose message names the field,
  /// its value and the bound it breaks.
  void validate(double Ts_s) const;

  /// The [controller] table of a design file (config/option.hpp); disturbance and
  /// repetitive live in [plant] and [repetitive] (design_spec_toml.cpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(method)
                 .required()
                 .one_of({{"lqg", Method::lqg}, {"pole_placement", Method::pole_placement}})
                 .doc("LQG (2.42)-(2.48) or pole placement (2.29)-(2.41)"));
    a->Visit(FESCTL_NVP(rho).at_most(1e12).above(0).doc("LQG weight of the control effort (2.42)"));
    a->Visit(FESCTL_NVP(Rd).doc("R̄_d: internal model in the controller's denominator (Table 2.2)"));
    a->Visit(FESCTL_NVP(Sd).doc("S̄_d: weighting factor of the numerator (empty = 1)"));
    a->Visit(FESCTL_NVP(observer_rise_time_s)
                 .at_most(3600)
                 .at_least(0)
                 .in_unit("s")
                 .doc("rise time of C (LQG) or A_o (pole placement); 0 = dead beat (2.55)-(2.56)"));
    a->Visit(FESCTL_NVP(observer_order).at_least(1).at_most(2).doc("order of that polynomial"));
    a->Visit(FESCTL_NVP(reference_rise_time_s)
                 .at_most(3600)
                 .at_least(0)
                 .in_unit("s")
                 .doc("rise time of A_r (2.51)"));
    a->Visit(FESCTL_NVP(reference_order).at_least(1).at_most(2).doc("order of A_r"));
    a->Visit(FESCTL_NVP(closed_loop_rise_time_s)
                 .at_most(3600)
                 .at_least(0)
                 .in_unit("s")
                 .doc("rise time of Ā_cl (pole placement, complete separation)"));
    a->Visit(FESCTL_NVP(closed_loop_order).at_least(1).at_most(2).doc("order of Ā_cl"));
    a->Visit(FESCTL_NVP(separation)
                 .one_of({{"complete", Separation::complete}, {"incomplete", Separation::incomplete}})
                 .doc("complete: reference poles cancelled (2.53); incomplete: Ā_cl = A_r A_o (2.54)"));
    a->Visit(FESCTL_NVP(cancel)
                 .one_of({{"none", Cancellation::none},
                          {"poles", Cancellation::poles},
                          {"zeros", Cancellation::zeros},
                          {"well_damped", Cancellation::well_damped}})
                 .doc("stable plant factors the controller cancels (§2.3.3)"));
    a->Visit(FESCTL_NVP(cancel_max_radius).above(0).below(1).doc("well_damped: radius below which ..."));
    a->Visit(FESCTL_NVP(cancel_min_damping).at_least(0).at_most(1).doc("... and damping above which factors cancel"));
    a->Visit(FESCTL_NVP(anti_windup)
                 .one_of({{"observer", AntiWindup::observer}, {"deadbeat", AntiWindup::deadbeat}})
                 .doc("windup observer A_aw (2.76)"));
    a->Visit(FESCTL_NVP(u_min).at_least(-1e6).at_most(1e6).unlimited_when_absent().doc(
        "lower limit of the control signal (absent: none)"));
    a->Visit(FESCTL_NVP(u_max).at_least(-1e6).at_most(1e6).unlimited_when_absent().doc(
        "upper limit of the control signal (absent: none)"));
    a->Visit(FESCTL_NVP(gain_scale)
                 .at_most(1e6)
                 .above(0)
                 .doc("k_p multiplying S and T (Schauer et al., IFAC 2000)"));
  }
};

std::string to_string(Method m);
std::string to_string(Separation s);
std::string to_string(Cancellation c);
std::string to_string(AntiWindup a);
std::string to_string(QFilter q);

}  // namespace fesctl::design
