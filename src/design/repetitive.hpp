#pragma once
// Plug-in repetitive controller (Schauer thesis §2.4, after Tomizuka and Chew/Tomizuka).
//
// The feedback loop R0 u = -S0 y (R0 = R̄ R_d, S0 = S̄ S_d, both scaled so R0 is monic) seen
// by the plug-in is
//   e_rc/u_rc = q^-nk B_p/A_p = q^-nk S0 B / (A R0 + q^-nk S0 B)               (2.58)-(2.59)
// B_p = B_p+ B_p-, B_p+ monic with the well-damped zeros (cancelled), and
//   B_rc/A_rc = k_r q^(-N+nk) Q A_p B_p-(q) / ((1 - Q q^-N) b B_p+)              (2.66)
//   b = (|b-_0| + ... + |b-_m|)^2 >= max |B_p-(e^-jw)|^2                         (2.62)-(2.63)
// with Q = 1 (2.60) or Q = (q + 2 + q^-1)/4. All polynomials are made causal by collecting
// the forward shifts of Q and B_p-(q) into the delay q^-(N - nk - deg B_p- - s_Q), which needs
// N >= nk + deg B_p- + s_Q (s_Q = 1 for the FIR filter).
// The combined RST polynomials are (2.73)-(2.75):
//   R = R1 A_rc / a_rc0,  S = S1 (A_rc + B_rc)/a_rc0,  T = T1 (A_rc + B_rc)/a_rc0
// where R1, S1, T1 are those of the feedback design (2.70)-(2.72).
#include <optional>
#include <vector>

#include "fesctl/design/design_spec.hpp"
#include "fesctl/design/rst_polynomials.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace fesctl::design {

struct RepetitiveController {
  RepetitiveSpec spec;
  int nk = 0;
  poly::Polynomial A_p, B_p;              ///< (2.59), B_p without the delay
  poly::Polynomial B_p_plus, B_p_minus;   ///< B_p+ monic
  double b = 1.0;                         ///< (2.63)
  poly::Polynomial A_rc, B_rc;            ///< (2.66), causal
};

/// Designs the plug-in for the loop (R0, S0) around plant. Throws std::invalid_argument
/// naming the value when N is too short for causality or the loop is unstable.
RepetitiveController design_repetitive(const model::TransferFunction& plant, const poly::Polynomial& R0,
                                       const poly::Polynomial& S0, const RepetitiveSpec& spec);

/// Q(e^-jw) of the robustness filter.
poly::Complex q_filter_response(QFilter q, double w_normalised);

/// Stability test (2.68) over w in [0, pi]: |1 - k_r A_p B_p-(e^jw) B̃_p/(b B_p+ Ã_p)| < 1/|Q|,
/// where B̃_p/Ã_p is the loop (R0, S0) around true_plant (the nominal plant when equal).
struct RepetitiveStability {
  bool stable = false;
  double worst_ratio = 0.0;   ///< max over w of |LHS| |Q| (< 1 means (2.68) holds)
  double w_worst_rad_s = 0.0;
};
RepetitiveStability repetitive_stability(const RepetitiveController& rc,
                                         const model::TransferFunction& true_plant, const poly::Polynomial& R0,
                                         const poly::Polynomial& S0, int grid_points = 4000);

/// (2.73)-(2.75): the RST of feedback + plug-in.
RstPolynomials combine_with_repetitive(const RstPolynomials& feedback, const RepetitiveController& rc);

/// Output disturbance d(k) = sin(2 pi k/N) + 0.5 sin(4 pi k/N + 1) (cadence and twice the
/// cadence, thesis §5.7): the first period p after which the per-period RMS of y with the
/// plug-in stays below 10 % of the steady per-period RMS of y with the feedback alone.
/// nullopt when that does not happen within max_periods.
std::optional<int> periods_to_10pct(const model::TransferFunction& plant, const RstPolynomials& feedback,
                                    const RstPolynomials& with_repetitive, int period_samples,
                                    int max_periods = 80);

}  // namespace fesctl::design
