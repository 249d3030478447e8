#include "fesctl/design/design_json.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "fesctl/design/polynomial_tools.hpp"

namespace fesctl::design {

namespace {

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json coeffs(const poly::Polynomial& p) { return p.coeffs(); }

nlohmann::json complex_list(const std::vector<poly::Complex>& z) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : z) out.push_back({v.real(), v.imag()});
  return out;
}

}  // namespace

nlohmann::json to_json(const Margins& m) {
  return {{"gain", finite_or_null(m.gain)},
          {"w_phase_crossover_rad_s", m.w_phase_crossover_rad_s},
          {"phase_deg", finite_or_null(m.phase_deg)},
          {"w_gain_crossover_rad_s", m.w_gain_crossover_rad_s},
          {"delay_s", finite_or_null(m.delay_s)},
          {"max_sensitivity", m.max_sensitivity},
          {"w_max_sensitivity_rad_s", m.w_max_sensitivity_rad_s},
          // null: unbounded (upper) or the loop is unstable at the nominal gain (both)
          {"gain_lower", std::isnan(m.gain_lower) ? nlohmann::json(nullptr) : nlohmann::json(m.gain_lower)},
          {"gain_upper", finite_or_null(m.gain_upper)},
          {"open_loop_unstable_poles", m.open_loop_unstable_poles}};
}

nlohmann::json design_to_json(const DesignProblem& problem, const Design& d,
                              std::span<const double> at_w_rad_s, std::span<const double> plant_gains) {
  if (!d.analysis)
    throw std::invalid_argument("design_to_json: the design carries no analysis (use design_controller)");
  const Analysis& an = *d.analysis;
  nlohmann::json j = nlohmann::json::object();
  if (!problem.description.empty()) j["description"] = problem.description;
  j["method"] = to_string(d.spec.method);
  j["Ts_s"] = d.plant.Ts_s();
  j["spec"] = design_problem_to_json(problem);  // the effective spec, defaults filled in
  j["R"] = coeffs(d.rst.R);
  j["S"] = coeffs(d.rst.S);
  j["T"] = coeffs(d.rst.T);
  j["A_aw"] = coeffs(d.rst.A_aw);
  j["u_min"] = finite_or_null(d.rst.u_min);
  j["u_max"] = finite_or_null(d.rst.u_max);
  j["gain_scale"] = d.spec.gain_scale;
  j["factors"] = {{"A_plus", coeffs(d.A_plus)}, {"B_plus", coeffs(d.B_plus)}, {"Rd", coeffs(d.Rd)},
                  {"Sd", coeffs(d.Sd)},         {"R_bar", coeffs(d.R_bar)},   {"S_bar", coeffs(d.S_bar)}};
  j["A_cl"] = coeffs(d.A_cl);
  j["closed_loop_poles"] = complex_list(an.closed_loop_poles);
  j["stable"] = an.stable;
  if (d.spec.method == Method::lqg) {
    j["lqg"] = {{"rho", d.spec.rho},
                {"Dc", coeffs(*d.Dc)},
                {"C", coeffs(*d.C)},
                {"max_degree_C", d.max_degree},
                {"equations", d.coupled_equations ? "coupled (2.44)-(2.45), Theorem 2.3.1"
                                                  : "implied (2.47), Theorem 2.3.2"}};
  } else {
    j["pole_placement"] = {{"A_cl_bar", coeffs(d.A_cl_bar)}, {"max_degree_A_cl_bar", d.max_degree}};
  }
  j["reference_model"] = {{"num", coeffs(d.H_r_num)}, {"den", coeffs(d.H_r_den)}};
  j["prefilter"] = {{"B_t", coeffs(d.B_t)}, {"A_t", coeffs(d.A_t)}};
  j["margins"] = to_json(an.margins);
  j["reference_step"] = {{"rise_time_s", finite_or_null(an.reference_step.rise_time_s)},
                         {"overshoot_pct", finite_or_null(an.reference_step.overshoot_pct)},
                         {"settling_time_s", finite_or_null(an.reference_step.settling_time_s)}};
  j["reference_gain"] = an.reference_gain;
  const ClosedLoop loop(d.plant, d.rst);
  nlohmann::json at = nlohmann::json::array();
  for (double w : at_w_rad_s) {
    const FrequencyPoint f = loop.at(w);
    at.push_back({{"w_rad_s", w},
                  {"S", std::abs(f.S)},
                  {"T", std::abs(f.T)},
                  {"W", std::abs(f.W)},
                  {"Sv", std::abs(f.Sv)},
                  {"Wv", std::abs(f.Wv)}});
  }
  j["at"] = at;
  if (d.repetitive) {
    const auto& rs = *an.repetitive_stability;
    j["repetitive"] = {{"period_samples", d.repetitive->spec.period_samples},
                       {"gain", d.repetitive->spec.gain},
                       {"q_filter", to_string(d.repetitive->spec.q_filter)},
                       {"stable", rs.stable},
                       {"worst_ratio", rs.worst_ratio},
                       {"w_worst_rad_s", rs.w_worst_rad_s},
                       {"b", d.repetitive->b},
                       {"max_sensitivity", finite_or_null(an.max_sensitivity_with_repetitive.value_or(NAN))},
                       {"periods_to_10pct", an.periods_to_10pct ? nlohmann::json(*an.periods_to_10pct)
                                                                : nlohmann::json(nullptr)}};
  }
  if (!plant_gains.empty()) {
    nlohmann::json rob = nlohmann::json::array();
    for (double g : plant_gains) {
      const model::TransferFunction scaled(d.plant.B() * g, d.plant.A(), d.plant.nk(), d.plant.Ts_s());
      const ClosedLoop l(scaled, d.rst);
      rob.push_back(
          {{"plant_gain", g}, {"stable", l.stable()}, {"max_pole_radius", spectral_radius(l.poles())}});
    }
    j["robustness"] = rob;
  }
  return j;
}

}  // namespace fesctl::design
