#include "fesctl/sessions/isotonic/isotonic_design.hpp"

#include <cmath>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "fesctl/design/closed_loop.hpp"
#include "fesctl/design/design_json.hpp"
#include "fesctl/design/lqg.hpp"
#include "fesctl/design/weighting_factors.hpp"
#include "fesctl/poly/algebra.hpp"

namespace fesctl::sessions {

namespace {
double dB(std::complex<double> z) { return 20.0 * std::log10(std::max(std::abs(z), 1e-12)); }
}  // namespace

nlohmann::json CadenceController::margins_json() const {
  return design::to_json(margins);  // an unbounded margin as null, as every design output writes it
}

nlohmann::json CadenceController::to_json() const {
  nlohmann::json j;
  j["with_sd"] = with_sd;
  j["accepted"] = accepted;
  j["refusal"] = refusal;
  j["omega_d_rad_s"] = omega_d_rad_s;
  j["R"] = design.rst.R.coeffs();
  j["S"] = design.rst.S.coeffs();
  j["T"] = design.rst.T.coeffs();
  j["A_aw"] = design.rst.A_aw.coeffs();
  j["Sd"] = design.Sd.coeffs();
  j["Rd"] = design.Rd.coeffs();
  if (design.Dc) j["Dc"] = design.Dc->coeffs();
  if (design.C) j["C"] = design.C->coeffs();
  j["A_cl"] = design.A_cl.coeffs();
  j["margins"] = margins_json();
  j["S_at_cadence"] = S_at_omega_d;
  j["W_at_cadence_us_per_rpm"] = W_at_omega_d;
  j["reference_rise_time_s"] = reference_rise_time_s;
  j["stable"] = design.analysis ? design.analysis->stable : false;
  return j;
}

CadenceController design_cadence_controller(const model::TransferFunction& plant,
                                            const IsotonicConfig& config, bool with_sd) {
  const double Ts = config.Ts_s();
  design::DesignSpec spec;
  spec.method = design::Method::lqg;
  spec.Rd = {design::WeightingFactor::integrator()};
  const double omega_d = config.design.sd_cadence_rpm * 2.0 * M_PI / 60.0;
  if (with_sd) spec.Sd = {design::WeightingFactor::sinusoid(omega_d)};
  spec.rho = config.design.rho;
  spec.observer_rise_time_s = config.design.t_obs_s;
  spec.observer_order = 2;
  spec.reference_rise_time_s = config.design.t_rF_s;
  spec.reference_order = 2;
  spec.separation = design::Separation::complete;
  spec.anti_windup = design::AntiWindup::observer;
  spec.u_min = 0.0;
  spec.u_max = config.safety.max_pulse_width_us;

  // A design that cannot be made on this identified model (an LQG condition, (2.48), a
  // common factor) is a refusal of the design stage, as failed margins are, not bad input.
  std::optional<design::Design> made;
  try {
    made.emplace(design::design_controller(plant, spec));
  } catch (const design::LqgConditionError& e) {
    CadenceController refused(with_sd, design::Design(plant, spec));
    refused.omega_d_rad_s = omega_d;
    refused.refusal = std::string("no design on the identified model: ") + e.what();
    return refused;
  } catch (const poly::NotCoprimeError& e) {
    CadenceController refused(with_sd, design::Design(plant, spec));
    refused.omega_d_rad_s = omega_d;
    refused.refusal = std::string("no design on the identified model: ") + e.what();
    return refused;
  }
  CadenceController c(with_sd, std::move(*made));
  c.omega_d_rad_s = omega_d;
  const design::Analysis& a = *c.design.analysis;
  c.margins = a.margins;
  c.reference_rise_time_s = a.reference_step.rise_time_s;
  const design::ClosedLoop loop(plant, c.design.rst);
  const design::FrequencyPoint at_d = loop.at(omega_d);
  c.S_at_omega_d = std::abs(at_d.S);
  c.W_at_omega_d = std::abs(at_d.W);

  const double w_max = M_PI / Ts;
  for (int i = 0; i < 400; ++i) {
    const double w = std::pow(10.0, -2.0 + (std::log10(w_max) + 2.0) * i / 399.0);
    const design::FrequencyPoint p = loop.at(std::min(w, w_max * 0.9999));
    c.bode.w_rad_s.push_back(w);
    c.bode.S_dB.push_back(dB(p.S));
    c.bode.T_dB.push_back(dB(p.T));
    c.bode.W_dB.push_back(dB(p.W));
    c.bode.R_dB.push_back(dB(p.Tr));
  }

  const DesignSettings& lim = config.design;
  if (!a.stable) {
    c.refusal = "the closed loop is unstable";
  } else if (c.margins.gain < lim.min_gain_margin) {
    c.refusal = fmt::format("gain margin {:.3g} < design.min_gain_margin = {}", c.margins.gain, lim.min_gain_margin);
  } else if (c.margins.phase_deg < lim.min_phase_margin_deg) {
    c.refusal = fmt::format("phase margin {:.3g} deg < design.min_phase_margin_deg = {}", c.margins.phase_deg,
                            lim.min_phase_margin_deg);
  } else if (c.margins.max_sensitivity > lim.max_sensitivity) {
    c.refusal = fmt::format("sensitivity peak {:.3g} > design.max_sensitivity = {}", c.margins.max_sensitivity,
                            lim.max_sensitivity);
  }
  c.accepted = c.refusal.empty();
  return c;
}

}  // namespace fesctl::sessions
