#include "fesctl/design/repetitive.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "fesctl/design/closed_loop.hpp"
#include "fesctl/design/polynomial_tools.hpp"
#include "fesctl/poly/algebra.hpp"

namespace fesctl::design {

namespace {

struct CausalQ {
  poly::Polynomial Qc;  // Q = q^shift Qc
  int shift;
};

CausalQ causal_q(QFilter q) {
  if (q == QFilter::fir3) return {poly::Polynomial{0.25, 0.5, 0.25}, 1};
  return {poly::Polynomial{1.0}, 0};
}

// B̃_p/Ã_p of the loop (R0, S0) around a plant, without its delay: T(w) e^{j w nk Ts}.
poly::Complex seen_without_delay(const model::TransferFunction& plant, const poly::Polynomial& R0,
                                 const poly::Polynomial& S0, double w_rad_s) {
  const double Ts = plant.Ts_s();
  const poly::Complex a = plant.A().at_frequency(w_rad_s, Ts);
  const poly::Complex b = plant.B().at_frequency(w_rad_s, Ts);
  const poly::Complex z_nk = std::polar(1.0, -w_rad_s * Ts * plant.nk());
  const poly::Complex r = R0.at_frequency(w_rad_s, Ts), s = S0.at_frequency(w_rad_s, Ts);
  return s * b / (a * r + z_nk * s * b);
}

double rms(const std::vector<double>& y, std::size_t from, std::size_t n) {
  double acc = 0.0;
  for (std::size_t k = from; k < from + n; ++k) acc += y[k] * y[k];
  return std::sqrt(acc / static_cast<double>(n));
}

}  // namespace

poly::Complex q_filter_response(QFilter q, double w) {
  if (q == QFilter::fir3) return {0.5 * (1.0 + std::cos(w)), 0.0};  // (e^jw + 2 + e^-jw)/4
  return {1.0, 0.0};
}

RepetitiveController design_repetitive(const model::TransferFunction& plant, const poly::Polynomial& R0,
                                       const poly::Polynomial& S0, const RepetitiveSpec& spec) {
  spec.validate();
  RepetitiveController rc;
  rc.spec = spec;
  rc.nk = plant.nk();
  rc.A_p = cleaned(plant.A() * R0 + plant.delayed_numerator() * S0);  // (2.58)-(2.59)
  if (!all_inside_unit_circle(rc.A_p.roots())) {
    throw std::invalid_argument("repetitive: the feedback loop A_p = " + rc.A_p.to_string() +
                                " is unstable; design a stabilising feedback first");
  }
  rc.B_p = cleaned(S0 * plant.B());
  const poly::Factorization f =
      poly::factor_well_damped(rc.B_p, spec.cancel_max_radius, spec.cancel_min_damping);
  rc.B_p_plus = f.cancellable;
  rc.B_p_minus = f.rest;
  double sum_abs = 0.0;
  for (double v : rc.B_p_minus.coeffs()) sum_abs += std::abs(v);
  rc.b = sum_abs * sum_abs;  // (2.63)
  const int m = rc.B_p_minus.degree();
  const CausalQ q = causal_q(spec.q_filter);
  const int delay = spec.period_samples - rc.nk - m - q.shift;
  if (delay < 0) {
    throw std::invalid_argument("repetitive: period_samples = " + std::to_string(spec.period_samples) +
                                " is too short; the plug-in (2.66) is causal only for N >= nk + deg B_p- + s_Q = " +
                                std::to_string(rc.nk + m + q.shift));
  }
  // B_rc = k_r q^-(N - nk - m - s_Q) Q_c A_p q^-m B_p-(q)                      (2.66)
  rc.B_rc = (q.Qc * rc.A_p * rc.B_p_minus.reciprocal() * spec.gain).shifted(delay);
  // A_rc = (1 - q^-(N - s_Q) Q_c) b B_p+
  const poly::Polynomial one_minus = poly::Polynomial{1.0} - q.Qc.shifted(spec.period_samples - q.shift);
  rc.A_rc = one_minus * rc.B_p_plus * rc.b;
  return rc;
}

RepetitiveStability repetitive_stability(const RepetitiveController& rc,
                                         const model::TransferFunction& true_plant, const poly::Polynomial& R0,
                                         const poly::Polynomial& S0, int grid_points) {
  RepetitiveStability out;
  out.worst_ratio = 0.0;
  const double Ts = true_plant.Ts_s();
  const int n = std::max(grid_points, 16);
  for (int i = 0; i < n; ++i) {
    const double w = std::numbers::pi * static_cast<double>(i) / (n - 1);  // normalised
    const double w_rad_s = w / Ts;
    const poly::Complex ap = rc.A_p.at_frequency(w_rad_s, Ts);
    const poly::Complex bm_fwd = std::conj(rc.B_p_minus.at_frequency(w_rad_s, Ts));  // B_p-(e^{+jw})
    const poly::Complex bp = rc.B_p_plus.at_frequency(w_rad_s, Ts);
    const poly::Complex seen = seen_without_delay(true_plant, R0, S0, w_rad_s);
    const poly::Complex lhs = 1.0 - rc.spec.gain * ap * bm_fwd * seen / (rc.b * bp);  // (2.68)
    const double ratio = std::abs(lhs) * std::abs(q_filter_response(rc.spec.q_filter, w));
    if (ratio > out.worst_ratio) {
      out.worst_ratio = ratio;
      out.w_worst_rad_s = w_rad_s;
    }
  }
  out.stable = out.worst_ratio < 1.0;
  return out;
}

RstPolynomials combine_with_repetitive(const RstPolynomials& fb, const RepetitiveController& rc) {
  RstPolynomials out = fb;
  const double a0 = rc.A_rc[0];
  const poly::Polynomial sum = rc.A_rc + rc.B_rc;
  out.R = cleaned(fb.R * rc.A_rc * (1.0 / a0));  // (2.75)
  out.S = cleaned(fb.S * sum * (1.0 / a0));      // (2.74)
  out.T = cleaned(fb.T * sum * (1.0 / a0));      // (2.73)
  return out;
}

std::optional<int> periods_to_10pct(const model::TransferFunction& plant, const RstPolynomials& feedback,
                                    const RstPolynomials& with_repetitive, int N, int max_periods) {
  if (N < 2) throw std::invalid_argument("periods_to_10pct: period_samples = " + std::to_string(N) + " < 2");
  const std::size_t total = static_cast<std::size_t>(N) * static_cast<std::size_t>(max_periods);
  std::vector<double> d(total);
  for (std::size_t k = 0; k < total; ++k) {
    const double ph = 2.0 * std::numbers::pi * static_cast<double>(k % static_cast<std::size_t>(N)) / N;
    d[k] = std::sin(ph) + 0.5 * std::sin(2.0 * ph + 1.0);
  }
  const std::vector<double> y_fb = ClosedLoop(plant, feedback).output_response_to_disturbance(d);
  const std::vector<double> y_rc = ClosedLoop(plant, with_repetitive).output_response_to_disturbance(d);
  const std::size_t n = static_cast<std::size_t>(N);
  const double baseline = rms(y_fb, total - n, n);
  if (!(baseline > 0.0) || !std::isfinite(baseline)) return std::nullopt;
  std::optional<int> first_below;
  for (int p = 0; p < max_periods; ++p) {
    const double r = rms(y_rc, static_cast<std::size_t>(p) * n, n);
    if (!std::isfinite(r)) return std::nullopt;
    if (r <= 0.1 * baseline) {
      if (!first_below) first_below = p + 1;
    } else {
      first_below.reset();
    }
  }
  return first_below;
}

}  // namespace fesctl::design
