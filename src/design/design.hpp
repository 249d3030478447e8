#pragma once
// A complete 2-DOF polynomial design and its analysis (Schauer thesis §2.3.8 steps 2-6, §2.4,
// §2.5). Nothing ships unanalysed: design_controller() returns the RST polynomials together
// with closed-loop poles, margins, sensitivity peak and the reference step; synthesize()
// skips the analysis for redesign inside a control loop (self-tuning, §6.4).
//
// Steps:
//  2. cancellation: A = A+ A-, B = B+ B- (2.23)-(2.26); R_d = R̄_d B+, S_d = S̄_d A+
//  3. R̄_d, S̄_d from the spec's factors (Table 2.2)
//  4a. pole placement: Ā_cl from a rise time (complete separation) or Ā_cl = A_r A_o
//      (incomplete); (2.39) checked; Ā R̄ + B̄ S̄ = Ā_cl (2.30)
//  4b. LQG: D_c from (2.46), C from the observer rise time with (2.48) checked, R̄, S̄ from
//      (2.47) (Theorem 2.3.2) or (2.44)-(2.45) (Theorem 2.3.1)
//  6. pre-filter (2.53)/(2.54), RST (2.70)-(2.72) with R monic, gain scale k_p on S and T,
//     windup observer A_aw, then the optional plug-in repetitive controller (2.66) and
//     (2.73)-(2.75).
#include <optional>
#include <string>
#include <vector>

#include "fesctl/design/closed_loop.hpp"
#include "fesctl/design/design_spec.hpp"
#include "fesctl/design/repetitive.hpp"
#include "fesctl/design/rst_polynomials.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace fesctl::design {

struct Analysis {
  std::vector<poly::Complex> closed_loop_poles;  ///< roots of A R + q^-nk B S of the final RST
  bool stable = false;
  Margins margins;  ///< of the feedback loop (2.70)-(2.72), without the plug-in
  /// max |S| (2.64) of the loop with the plug-in (the classical margins are not meaningful for
  /// a loop with N poles next to the unit circle).
  std::optional<double> max_sensitivity_with_repetitive;
  StepMetrics reference_step;
  double reference_gain = 0.0;  ///< T_r(1), 1 by design
  std::optional<RepetitiveStability> repetitive_stability;  ///< (2.68), nominal plant
  std::optional<int> periods_to_10pct;
};

struct Design {
  Design(model::TransferFunction plant_in, DesignSpec spec_in)
      : plant(std::move(plant_in)), spec(std::move(spec_in)) {}

  model::TransferFunction plant;
  DesignSpec spec;

  poly::Polynomial A_plus{1.0}, A_minus{1.0}, B_plus{1.0}, B_minus{1.0};  ///< B- without q^-nk
  poly::Polynomial Rd_bar{1.0}, Sd_bar{1.0};
  poly::Polynomial Rd{1.0}, Sd{1.0};            ///< R_d = R̄_d B+, S_d = S̄_d A+
  poly::Polynomial R_bar{1.0}, S_bar{0.0};
  poly::Polynomial A_cl{1.0};                   ///< R̄ R_d A + q^-nk S̄ S_d B (2.12)
  poly::Polynomial A_cl_bar{1.0};               ///< Ā_cl (2.25)
  poly::Polynomial A_r{1.0}, A_o{1.0};          ///< reference model / observer polynomial
  std::optional<poly::Polynomial> Dc, C;        ///< LQG only
  bool coupled_equations = false;               ///< LQG solved by Theorem 2.3.1
  int max_degree = 0;                           ///< (2.39) for Ā_cl or (2.48) for C
  double diophantine_residual = 0.0;
  poly::Polynomial B_t{1.0}, A_t{1.0};          ///< pre-filter
  poly::Polynomial H_r_num{1.0}, H_r_den{1.0};  ///< reference model (2.51)
  RstPolynomials feedback_rst;                  ///< (2.70)-(2.72), gain scaled
  std::optional<RepetitiveController> repetitive;
  RstPolynomials rst;                           ///< what control::Rst runs ((2.73)-(2.75) with plug-in)
  std::optional<Analysis> analysis;

  /// The feedback loop polynomials R0 = R̄ R_d, S0 = k_p S̄ S_d scaled so R0 is monic.
  poly::Polynomial R0() const;
  poly::Polynomial S0() const;
};

/// Robustness requirements a session checks before it closes the loop. The defaults are the
/// thesis' design goal s_m = max|S| < 2, which guarantees g_m >= 2 and phi_m >= 29 deg
/// (2.20)-(2.22).
struct MarginRequirements {
  double max_sensitivity = 2.0;
  double min_gain_margin = 2.0;
  double min_phase_margin_deg = 29.0;
  double min_delay_margin_s = 0.0;
  bool require_repetitive_stability = true;  ///< (2.68) when a plug-in is present
};

/// Empty when the analysed design meets the requirements (and is stable); otherwise one
/// message per violated requirement naming the value, e.g. "max|S| = 2.31 >= 2".
std::vector<std::string> margin_violations(const Analysis& a, const MarginRequirements& req = {});

/// Design and analyse. Throws std::invalid_argument (or LqgConditionError,
/// poly::NotCoprimeError) naming the failing value or condition.
Design design_controller(const model::TransferFunction& plant, const DesignSpec& spec);
/// Design without the analysis (fast path for redesign in the loop).
Design synthesize(const model::TransferFunction& plant, const DesignSpec& spec);
/// Analysis of a synthesised design.
Analysis analyze(const Design& d);

}  // namespace fesctl::design
