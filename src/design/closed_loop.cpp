#include "fesctl/design/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fesctl/design/polynomial_tools.hpp"
#include "fesctl/model/step_info.hpp"

namespace fesctl::design {

ClosedLoop::ClosedLoop(const model::TransferFunction& plant, const RstPolynomials& rst)
    : Ts_s_(plant.Ts_s()),
      A_(plant.A()),
      Bd_(plant.delayed_numerator()),
      R_(rst.R),
      S_(rst.S),
      T_(rst.T),
      P_(plant.A() * rst.R + plant.delayed_numerator() * rst.S),
      AR_(plant.A() * rst.R),
      BS_(plant.delayed_numerator() * rst.S) {}

std::vector<poly::Complex> ClosedLoop::poles() const { return P_.trimmed(1e-14).roots(); }

bool ClosedLoop::stable() const { return all_inside_unit_circle(poles()); }

poly::Complex ClosedLoop::loop(double w) const {
  return Bd_.at_frequency(w, Ts_s_) * S_.at_frequency(w, Ts_s_) /
         (A_.at_frequency(w, Ts_s_) * R_.at_frequency(w, Ts_s_));
}

poly::Complex ClosedLoop::loop_on_circle(double theta, double radius) const {
  const poly::Complex q_inv = std::polar(1.0 / radius, -theta);
  return BS_.evaluate(q_inv) / AR_.evaluate(q_inv);
}

FrequencyPoint ClosedLoop::at(double w) const {
  const poly::Complex a = A_.at_frequency(w, Ts_s_), b = Bd_.at_frequency(w, Ts_s_);
  const poly::Complex r = R_.at_frequency(w, Ts_s_), s = S_.at_frequency(w, Ts_s_);
  const poly::Complex t = T_.at_frequency(w, Ts_s_), p = P_.at_frequency(w, Ts_s_);
  FrequencyPoint f;
  f.w_rad_s = w;
  f.S = a * r / p;
  f.T = b * s / p;
  f.W = a * s / p;
  f.Sv = b * r / p;
  f.Wv = a * r / p;
  f.Tr = b * t / p;
  f.L = b * s / (a * r);
  return f;
}

std::vector<double> ClosedLoop::reference_step_response(int n) const {
  const model::TransferFunction tr(Bd_ * T_, P_, 0, Ts_s_);
  return tr.step_response(n);
}

std::vector<double> ClosedLoop::output_response_to_disturbance(const std::vector<double>& d) const {
  const model::TransferFunction s(A_ * R_, P_, 0, Ts_s_);
  return s.simulate(d);
}

namespace {

// Step response of B / A (a_0 = 1, no delay) over n samples by (2.1): with u = 1 the input
// sum is the running sum b_0 + b_1 + ... (b_i * 1.0 is exact), formed once. a_1 y(k-1) is
// subtracted last, so each sample waits for the previous one through one product and one
// difference instead of through all na of them (model::TransferFunction::simulate sums in
// index order): about 3x faster for the degree-8 M1 loop. The samples differ from
// tr.step_response(n) in the last bits; the M1 settling time, where the response crosses its
// band slowly, by 4e-9 relative.
std::vector<double> step_samples(const poly::Polynomial& B, const poly::Polynomial& A, int n) {
  std::vector<double> y;
  y.reserve(static_cast<std::size_t>(std::max(n, 0)));  // filled in order, not zeroed first
  const int nb = B.size(), na = A.size();
  const double* b = B.coeffs().data();
  const double* a = A.coeffs().data();
  const double* out = y.data();
  double input_sum = 0.0;
  for (int k = 0; k < n; ++k) {
    if (k < nb) input_sum += b[k];
    double acc = input_sum;
    if (k >= na - 1) {  // all of y(k - na + 1) .. y(k - 2) exist (nearly every sample)
      for (int i = na - 1; i >= 2; --i) acc -= a[i] * out[k - i];
    } else {
      for (int i = k; i >= 2; --i) acc -= a[i] * out[k - i];
    }
    if (na > 1 && k >= 1) acc -= a[1] * out[k - 1];
    y.push_back(acc);
  }
  return y;
}

}  // namespace

StepMetrics ClosedLoop::reference_step(int max_samples) const {
  const model::TransferFunction tr(Bd_ * T_, P_, 0, Ts_s_);
  return reference_step(tr.poles(), max_samples);
}

StepMetrics ClosedLoop::reference_step(const std::vector<poly::Complex>& closed_loop_poles,
                                       int max_samples) const {
  StepMetrics m;
  m.final_value = m.rise_time_s = m.overshoot_pct = m.settling_time_s = std::numeric_limits<double>::quiet_NaN();
  const model::TransferFunction tr(Bd_ * T_, P_, 0, Ts_s_);
  // The poles once (model::step_info(tr) would find them three times: stable(), its own
  // stability check, the horizon of model::step_horizon, whose formula this repeats).
  double radius = 0.0;
  for (const poly::Complex& p : closed_loop_poles) radius = std::max(radius, std::abs(p));
  if (!(radius < 1.0)) return m;
  try {
    const double tau_s = radius == 0.0 ? 0.0 : -Ts_s_ / std::log(radius);
    const double n = 12.0 * tau_s / Ts_s_ + tr.nk() + tr.B().size() + tr.A().size() + 20.0;
    const int samples = static_cast<int>(std::min<double>(std::ceil(n), max_samples));
    const model::StepInfo info =
        model::step_info(step_samples(tr.B(), tr.A(), samples), Ts_s_, tr.dc_gain(), {});
    m.final_value = info.y_final;
    m.rise_time_s = info.rise_time_s;
    m.overshoot_pct = info.overshoot_pct;
    m.settling_time_s = info.settling_time_s;
  } catch (const std::exception&) {
    // A reference response that never crosses its rise levels keeps NaN metrics.
  }
  return m;
}

Margins unity_feedback_margins(const model::TransferFunction& loop, int grid_points) {
  RstPolynomials unity;
  unity.R = poly::Polynomial{1.0};
  unity.S = poly::Polynomial{1.0};
  unity.T = poly::Polynomial{1.0};
  unity.Ts_s = loop.Ts_s();
  return ClosedLoop(loop, unity).margins(grid_points);
}

Margins unity_feedback_margins(const model::TransferFunction& loop) {
  RstPolynomials unity;
  unity.R = poly::Polynomial{1.0};
  unity.S = poly::Polynomial{1.0};
  unity.T = poly::Polynomial{1.0};
  unity.Ts_s = loop.Ts_s();
  return ClosedLoop(loop, unity).margins();
}

}  // namespace fesctl::design
