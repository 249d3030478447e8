#include "fesctl/control/repetitive_rst_law.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace fesctl::control {

namespace {

// Q = q^s_Q Q_c: the causal part of the robustness filter, as design_repetitive uses it.
poly::Polynomial causal_q(design::QFilter q) {
  if (q == design::QFilter::fir3) return poly::Polynomial{0.25, 0.5, 0.25};
  return poly::Polynomial{1.0};
}
int q_shift(design::QFilter q) { return q == design::QFilter::fir3 ? 1 : 0; }

RepetitiveRstLaw::Filter filter(std::span<const double> c, const char* name) {
  if (c.size() > RepetitiveRstLaw::kMaxTaps) {
    throw std::invalid_argument(std::string("repetitive RST: filter ") + name + " has " +
                                std::to_string(c.size()) + " coefficients, more than the run-time limit " +
                                std::to_string(RepetitiveRstLaw::kMaxTaps));
  }
  RepetitiveRstLaw::Filter f;
  f.n = c.size();
  for (std::size_t i = 0; i < c.size(); ++i) f.c[i] = c[i];
  return f;
}

}  // namespace

RepetitiveRstLaw prepare_repetitive_rst_law(const design::RstPolynomials& fb,
                                            const design::RepetitiveController& rc) {
  fb.validate();
  const int N = rc.spec.period_samples;
  const int s_q = q_shift(rc.spec.q_filter);
  const int m = rc.B_p_minus.degree();
  const int d = N - rc.nk - m - s_q;
  const double a0 = rc.A_rc[0];
  if (d < 0 || N - s_q < 1) {
    throw std::invalid_argument("repetitive RST: period_samples = " + std::to_string(N) +
                                " gives the delay d = " + std::to_string(d) + " < 0 (2.66)");
  }
  if (!(std::abs(a0 - rc.b) <= 1e-12 * std::abs(rc.b)) || std::abs(rc.B_p_plus[0] - 1.0) > 1e-12) {
    throw std::invalid_argument("repetitive RST: A_rc[0] = " + std::to_string(a0) +
                                " is not b B_p+(0) = " + std::to_string(rc.b) + " (B_p+ monic, (2.66))");
  }
  for (int i = 0; i < d; ++i) {
    if (rc.B_rc[i] != 0.0) {
      throw std::invalid_argument("repetitive RST: B_rc[" + std::to_string(i) +
                                  "] = " + std::to_string(rc.B_rc[i]) +
                                  " is not zero; B_rc must be delayed by d = " + std::to_string(d));
    }
  }
  const poly::Polynomial Qc = causal_q(rc.spec.q_filter);
  const poly::Polynomial R1_Bp = fb.R * rc.B_p_plus;
  std::vector<double> f(rc.B_rc.coeffs().begin() + d, rc.B_rc.coeffs().end());  // B_rc/a0 = q^-d F
  for (double& v : f) v /= a0;

  std::vector<double> a = fb.A_aw.coefficient_vector();  // A_aw - 1
  a[0] = 0.0;

  RepetitiveRstLaw law;
  law.t1 = filter(fb.T.coefficient_span(), "T1");
  law.s1 = filter(fb.S.coefficient_span(), "S1");
  law.bp = filter(rc.B_p_plus.coefficient_span(), "B_p+");
  law.g = filter(R1_Bp.coefficient_span(), "G = R1 B_p+");
  law.a = filter(a, "A_aw - 1");
  law.qc = filter(Qc.coefficient_span(), "Q_c");
  law.z2_e = filter(f, "F = B_rc q^d / a0");
  law.period_samples = N;
  law.delay_z1 = N - s_q;
  law.delay_z2 = d;
  law.u_min = fb.u_min;
  law.u_max = fb.u_max;
  return law;
}

std::optional<RepetitiveRstLaw> repetitive_rst_law_for_period(const RepetitiveRstLaw& law, int N) noexcept {
  const int s_q = law.period_samples - law.delay_z1;         // the Q filter's forward shift
  const int d_offset = law.period_samples - law.delay_z2;    // nk + deg B_p- + s_Q
  if (N - s_q < 1 || N - d_offset < 0) return std::nullopt;  // (2.66) not causal
  std::optional<RepetitiveRstLaw> r(law);
  r->period_samples = N;
  r->delay_z1 = N - s_q;
  r->delay_z2 = N - d_offset;
  return r;
}

}  // namespace fesctl::control
