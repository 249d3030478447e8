#include "fesctl/design/design.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "fesctl/design/lqg.hpp"
#include "fesctl/design/pole_placement.hpp"
#include "fesctl/design/polynomial_tools.hpp"
#include "fesctl/design/reference_model.hpp"
#include "fesctl/design/rise_time_polynomial.hpp"
#include "fesctl/poly/algebra.hpp"

namespace fesctl::design {

namespace {

void cancel_factors(Design& d) {
  const poly::Polynomial& A = d.plant.A();
  const poly::Polynomial& B = d.plant.B();
  const DesignSpec& s = d.spec;
  d.A_plus = poly::Polynomial{1.0};
  d.A_minus = A;
  d.B_plus = poly::Polynomial{1.0};
  d.B_minus = B;
  const bool poles = s.cancel == Cancellation::poles;
  const bool zeros = s.cancel == Cancellation::zeros;
  const bool damped = s.cancel == Cancellation::well_damped;
  if (poles || damped) {
    const poly::Factorization f = damped ? poly::factor_well_damped(A, s.cancel_max_radius, s.cancel_min_damping)
                                         : poly::factor_stable(A);
    d.A_plus = f.cancellable;
    d.A_minus = f.rest;
  }
  if ((zeros || damped) && B.degree() > 0) {
    const poly::Factorization f = damped ? poly::factor_well_damped(B, s.cancel_max_radius, s.cancel_min_damping)
                                         : poly::factor_stable(B);
    d.B_plus = f.cancellable;
    d.B_minus = f.rest;
  }
}

poly::Polynomial monic(const poly::Polynomial& p) { return p * (1.0 / p[0]); }

}  // namespace

poly::Polynomial Design::R0() const { return cleaned(R_bar * Rd * (1.0 / (R_bar[0] * Rd[0]))); }
poly::Polynomial Design::S0() const {
  return cleaned(S_bar * Sd * (spec.gain_scale / (R_bar[0] * Rd[0])));
}

Design synthesize(const model::TransferFunction& plant, const DesignSpec& spec) {
  const double Ts = plant.Ts_s();
  spec.validate(Ts);
  Design d(plant, spec);
  // Steps 2-3: factors (2.23)-(2.24).
  cancel_factors(d);
  d.Rd_bar = product(spec.Rd, Ts);
  d.Sd_bar = product(spec.Sd, Ts);
  d.Rd = d.Rd_bar * d.B_plus;
  d.Sd = d.Sd_bar * d.A_plus;
  const poly::Polynomial B_minus_delayed = d.B_minus.shifted(plant.nk());
  d.A_r = rise_time_polynomial(spec.reference_rise_time_s, Ts, spec.reference_order);
  bool A_r_is_factor = false;

  if (spec.method == Method::pole_placement) {
    // Step 4a: (2.29)-(2.41).
    const poly::Polynomial A_bar = d.Rd_bar * d.A_minus;
    const poly::Polynomial B_bar = d.Sd_bar * B_minus_delayed;
    if (spec.separation == Separation::complete) {
      d.A_cl_bar = rise_time_polynomial(spec.closed_loop_rise_time_s, Ts, spec.closed_loop_order);
      d.A_o = d.A_cl_bar;
    } else {
      d.A_o = rise_time_polynomial(spec.observer_rise_time_s, Ts, spec.observer_order);
      d.A_cl_bar = d.A_r * d.A_o;
      A_r_is_factor = true;
    }
    PolePlacementSolution pp = place_poles(A_bar, B_bar, d.A_cl_bar);
    d.R_bar = std::move(pp.R_bar);
    d.S_bar = std::move(pp.S_bar);
    d.max_degree = pp.max_degree_A_cl_bar;
    d.diophantine_residual = pp.residual;
  } else {
    // Step 4b: (2.42)-(2.48).
    LqgProblem p;
    p.A = plant.A();
    p.B_delayed = plant.delayed_numerator();
    p.Rd = d.Rd;
    p.Sd = d.Sd;
    p.rho = spec.rho;
    p.C = rise_time_polynomial(spec.observer_rise_time_s, Ts, spec.observer_order);
    if (spec.disturbance) p.disturbance = product(*spec.disturbance, Ts);
    LqgSolution s = solve_lqg(p);
    d.Dc = std::move(s.Dc);
    d.C = p.C;
    d.A_o = p.C;
    d.R_bar = std::move(s.R_bar);
    d.S_bar = std::move(s.S_bar);
    d.coupled_equations = s.coupled;
    d.max_degree = s.max_degree_C;
    d.diophantine_residual = s.residual;
    d.A_cl_bar = exact_divide(s.A_cl, d.A_plus * d.B_plus, "LQG: D_c C / (A+ B+)", 1e-6);
  }
  d.A_cl = cleaned(d.R_bar * d.Rd * plant.A() + plant.delayed_numerator() * d.S_bar * d.Sd);  // (2.12)

  // Step 6: reference model and pre-filter (2.49)-(2.54).
  const Prefilter pf = design_prefilter(d.A_cl, d.B_plus, B_minus_delayed, d.A_r, A_r_is_factor);
  d.B_t = pf.B_t;
  d.A_t = pf.A_t;
  d.H_r_num = pf.H_r_num;
  d.H_r_den = pf.H_r_den;

  // RST (2.70)-(2.72), R monic; k_p scales S and T.
  const double n0 = d.R_bar[0] * d.Rd[0] * d.A_t[0];
  if (n0 == 0.0 || !std::isfinite(n0)) {
    throw std::invalid_argument("RST: R̄(0) R_d(0) A_t(0) = " + std::to_string(n0) + " cannot be normalised");
  }
  RstPolynomials& fb = d.feedback_rst;
  fb.R = cleaned(d.R_bar * d.Rd * d.A_t * (1.0 / n0));
  fb.S = cleaned(d.S_bar * d.Sd * d.A_t * (spec.gain_scale / n0));
  fb.T = cleaned(d.B_t * (spec.gain_scale / n0));
  if (fb.R[0] != 1.0) {
    poly::Coefficients c = fb.R.coeffs();
    c[0] = 1.0;  // exact monic
    fb.R = poly::Polynomial(std::move(c));
  }
  if (spec.anti_windup == AntiWindup::deadbeat) {
    fb.A_aw = poly::Polynomial{1.0};
  } else if (spec.method == Method::lqg) {
    fb.A_aw = monic(*d.Dc);  // §6.3
  } else {
    fb.A_aw = monic(d.A_o);  // §5.7: A_o (incomplete), Ā_cl (complete)
  }
  fb.u_min = spec.u_min;
  fb.u_max = spec.u_max;
  fb.Ts_s = Ts;
  fb.validate();

  d.rst = fb;
  if (spec.repetitive) {
    d.repetitive = design_repetitive(plant, d.R0(), d.S0(), *spec.repetitive);
    d.rst = combine_with_repetitive(fb, *d.repetitive);
    d.rst.validate();
  }
  return d;
}

Analysis analyze(const Design& d) {
  Analysis a;
  const ClosedLoop loop(d.plant, d.rst);
  a.closed_loop_poles = loop.poles();
  a.stable = all_inside_unit_circle(a.closed_loop_poles);
  // Without a repetitive controller rst has feedback_rst's R and S: one loop serves both.
  const bool same_feedback =
      d.rst.R.coeffs() == d.feedback_rst.R.coeffs() && d.rst.S.coeffs() == d.feedback_rst.S.coeffs();
  a.margins = same_feedback ? loop.margins() : ClosedLoop(d.plant, d.feedback_rst).margins();
  if (d.repetitive) a.max_sensitivity_with_repetitive = loop.margins(4000).max_sensitivity;
  a.reference_gain = loop.at(0.0).Tr.real();
  if (a.stable)
    a.reference_step = loop.reference_step(a.closed_loop_poles);
  else {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    a.reference_step = StepMetrics{nan, nan, nan, nan};
  }
  if (d.repetitive) {
    a.repetitive_stability = repetitive_stability(*d.repetitive, d.plant, d.R0(), d.S0());
    if (a.stable) a.periods_to_10pct = periods_to_10pct(d.plant, d.feedback_rst, d.rst, d.repetitive->spec.period_samples);
  }
  return a;
}

std::vector<std::string> margin_violations(const Analysis& a, const MarginRequirements& req) {
  std::vector<std::string> out;
  auto fmt = [](const char* what, double v, const char* op, double limit) {
    std::ostringstream os;
    os << what << " = " << v << " " << op << " " << limit;
    return os.str();
  };
  if (!a.stable) out.push_back("closed loop is unstable (max |pole| = " + std::to_string(spectral_radius(a.closed_loop_poles)) + ")");
  const double sm = std::max(a.margins.max_sensitivity, a.max_sensitivity_with_repetitive.value_or(0.0));
  if (!(sm < req.max_sensitivity)) out.push_back(fmt("max|S|", sm, ">=", req.max_sensitivity));
  if (!(a.margins.gain >= req.min_gain_margin)) out.push_back(fmt("gain margin", a.margins.gain, "<", req.min_gain_margin));
  if (!(a.margins.phase_deg >= req.min_phase_margin_deg))
    out.push_back(fmt("phase margin (deg)", a.margins.phase_deg, "<", req.min_phase_margin_deg));
  if (!(a.margins.delay_s >= req.min_delay_margin_s))
    out.push_back(fmt("delay margin (s)", a.margins.delay_s, "<", req.min_delay_margin_s));
  if (req.require_repetitive_stability && a.repetitive_stability && !a.repetitive_stability->stable)
    out.push_back(fmt("repetitive stability ratio (2.68)", a.repetitive_stability->worst_ratio, ">=", 1.0));
  return out;
}

Design design_controller(const model::TransferFunction& plant, const DesignSpec& spec) {
  Design d = synthesize(plant, spec);
  d.analysis = analyze(d);
  return d;
}

}  // namespace fesctl::design
