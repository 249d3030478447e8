#pragma once
// Stage 3 of the isotonic session: the LQG cadence controller (seed 000 §3.3, thesis
// §6.3.1) and its analysis.
//
//   J = E{(S_d v)^2 + rho (R_d w)^2},  R_d = Delta = 1 - q^-1 (integral action),
//   S_d = D_s = 1 - 2 cos(omega_d Ts) q^-1 + q^-2 at omega_d = 2 pi v_r / 60   (6.1)
//   (50 rpm -> 5.24 rad/s), C from t_obs, A_m from t_rF (critically damped, (2.56)),
//   complete separation of tracking and disturbance response (prefilter B_t/A_t).
// With S_d the closed loop has |W(omega_d)| = 0 and |S(omega_d)| = 1 (seed 000 §4.2): the
// intra-cycle ripple passes to the cadence but does not move the pulse width.
//
// The same design with S_d = 1 is made for comparison (the ripple then reaches w).
// The design is refused -- the session does not continue -- when the closed loop is
// unstable or its gain margin, phase margin or sensitivity peak miss the file's limits.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/design/design.hpp"
#include "fesctl/model/transfer_function.hpp"
#include "fesctl/sessions/isotonic/isotonic_config.hpp"

namespace fesctl::sessions {

struct BodeData {
  std::vector<double> w_rad_s;
  std::vector<double> S_dB, T_dB, W_dB, R_dB;  ///< |S|, |T|, |W| (us/rpm), |R| = |T_r|
};

struct CadenceController {
  CadenceController(bool with_sd_in, design::Design design_in)
      : with_sd(with_sd_in), design(std::move(design_in)) {}
  bool with_sd = true;
  design::Design design;
  design::Margins margins;
  bool accepted = false;
  std::string refusal;  ///< why not accepted (empty when accepted)
  double omega_d_rad_s = 0.0;
  double S_at_omega_d = 0.0, W_at_omega_d = 0.0;  ///< magnitudes at the cadence frequency
  double reference_rise_time_s = 0.0;             ///< 10-90 % of the designed R step
  BodeData bode;
  /// summary.json "controller.with_sd|without_sd": R, S, T, A_aw, S_d, R_d, D_c, C, A_cl,
  /// margins, |S| and |W| at the cadence frequency, accepted/refusal (not the Bode data).
  nlohmann::json to_json() const;
  nlohmann::json margins_json() const;
};

/// Designs and analyses; does not throw for failed margins nor for a design impossible on
/// this model (an LQG condition, (2.48), a common factor): accepted = false, refusal says why.
CadenceController design_cadence_controller(const model::TransferFunction& plant,
                                            const IsotonicConfig& config, bool with_sd);

}  // namespace fesctl::sessions
