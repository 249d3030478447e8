#pragma once
// The RST law of feedback + plug-in repetitive controller (Schauer thesis (2.73)-(2.75)) kept
// in factored form for the run time (control::RepetitiveRst), instead of the dense products
// R = R1 A_rc/a0, S = S1 (A_rc + B_rc)/a0, T = T1 (A_rc + B_rc)/a0 that control::Rst runs.
//
// With e1 = T1 r - S1 y, A_rc/a0 = (1 - q^-L Q_c) B_p+ (L = N - s_Q) and
// B_rc/a0 = q^-d F, F = Q_c (k_r/b) A_p B_p-* (d = N - nk - deg B_p- - s_Q) (2.66), the
// anti-windup law (2.76) A_aw ū = T r - S y + (A_aw - R) u, R = R1 A_rc/a0, becomes
//
//   w = G u - B_p+ e1   (G = R1 B_p+, monic: the feedback part of R u - T r + S y)
//   ū(k) = sum_{i>=1} a_i (u - ū)(k - i) - (w(k) - u(k)) + Q_c w(k - L) + z2(k - d),  z2 = F e1
//
// where a_i are the coefficients of A_aw (a_0 = 1) and w(k) - u(k) uses only past u. u - ū is
// zero while the output does not saturate. G, B_p+, F and Q_c do not depend on N, so a law
// for another N of the same loop differs only in the delays L and d.
#include <array>
#include <cstddef>
#include <optional>

#include "fesctl/design/repetitive.hpp"
#include "fesctl/design/rst_polynomials.hpp"

namespace fesctl::control {

struct RepetitiveRstLaw {
  /// Longest short filter a law may hold (coefficients); prepare throws beyond it.
  static constexpr std::size_t kMaxTaps = 24;
  using Taps = std::array<double, kMaxTaps>;
  struct Filter {
    Taps c{};           ///< c[0] multiplies the newest sample
    std::size_t n = 0;  ///< number of coefficients used
    bool operator==(const Filter&) const = default;
  };

  Filter t1, s1;           ///< e1 = T1 r - S1 y (2.72), (2.71)
  Filter bp;               ///< B_p+ on e1
  Filter g;                ///< G = R1 B_p+ on u (g.c[0] = 1)
  Filter a;                ///< A_aw - 1 on u - ū (a.c[0] = 0)
  Filter qc;               ///< Q_c on w at delay L
  Filter z2_e;             ///< z2 = F e1
  int period_samples = 0;  ///< N
  int delay_z1 = 1;        ///< L = N - s_Q >= 1
  int delay_z2 = 0;        ///< d = N - nk - deg B_p- - s_Q >= 0
  double u_min = 0.0, u_max = 0.0;

  /// True when the filters that produce the stored signals e1, w, z2 are the same (a law for
  /// another N of the same loop): the controller then swaps it in by changing delays.
  bool same_signal_filters(const RepetitiveRstLaw& o) const noexcept {
    return t1 == o.t1 && s1 == o.s1 && bp == o.bp && g == o.g && z2_e == o.z2_e;
  }
};

/// From the feedback RST (2.70)-(2.72) with its A_aw and limits, and the plug-in designed for
/// it (design::design_repetitive with R0, S0 of the same design). Throws std::invalid_argument
/// naming the value when the feedback is invalid (RstPolynomials::validate), a filter is longer
/// than kMaxTaps, or the plug-in is inconsistent (A_rc[0] != b, B_rc not delayed by d).
RepetitiveRstLaw prepare_repetitive_rst_law(const design::RstPolynomials& feedback,
                                            const design::RepetitiveController& rc);

/// The law of the same loop for another period N (the reference cadence sets N by (5.33)):
/// the plug-in's filters G, B_p+, F and Q_c of (2.66), (2.73)-(2.75) depend on the feedback
/// loop, not on N, so only the delays L = N - s_Q and d = N - nk - deg B_p- - s_Q change; both
/// offsets are read from `law` (N - L and N - d). This is the redesign for a new N: no plug-in
/// design, no polynomial, equal to prepare_repetitive_rst_law of the full design for N.
/// nullopt when N is too short for causality (d < 0, L < 1). noexcept, allocation-free.
std::optional<RepetitiveRstLaw> repetitive_rst_law_for_period(const RepetitiveRstLaw& law,
                                                              int period_samples) noexcept;

}  // namespace fesctl::control
