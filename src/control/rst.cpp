#include "fesctl/control/rst.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::control {

namespace {

std::size_t longest(const design::RstPolynomials& p) {
  return static_cast<std::size_t>(std::max({p.R.size(), p.S.size(), p.T.size(), p.A_aw.size()}));
}

bool finite(std::span<const double> p) {
  for (double v : p)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

Rst::Rst(const design::RstPolynomials& p, std::size_t max_coefficients)
    : capacity_(std::max(max_coefficients, longest(p))), u_min_(p.u_min), u_max_(p.u_max) {
  p.validate();
  if (max_coefficients != 0 && max_coefficients < longest(p)) {
    throw std::invalid_argument("Rst: max_coefficients = " + std::to_string(max_coefficients) +
                                " is smaller than the longest polynomial (" + std::to_string(longest(p)) + ")");
  }
  R_.assign(capacity_, 0.0);
  S_.assign(capacity_, 0.0);
  T_.assign(capacity_, 0.0);
  Aaw_.assign(capacity_, 0.0);
  r_hist_.assign(capacity_, 0.0);
  y_hist_.assign(capacity_, 0.0);
  u_hist_.assign(capacity_, 0.0);
  v_hist_.assign(capacity_, 0.0);
  if (!load(p)) throw std::invalid_argument("Rst: controller coefficients are not finite");
}

bool Rst::load(const design::RstPolynomials& p) noexcept {
  return load(p.R.coefficient_span(), p.S.coefficient_span(), p.T.coefficient_span(),
              p.A_aw.coefficient_span(), p.u_min, p.u_max);
}

bool Rst::load(std::span<const double> R, std::span<const double> S, std::span<const double> T,
               std::span<const double> A_aw, double u_min, double u_max) noexcept {
  if (std::max({R.size(), S.size(), T.size(), A_aw.size()}) > capacity_) return false;
  if (R.empty() || S.empty() || T.empty() || A_aw.empty()) return false;
  if (!finite(R) || !finite(S) || !finite(T) || !finite(A_aw)) return false;
  if (std::abs(R[0] - 1.0) > 1e-9 || std::abs(A_aw[0] - 1.0) > 1e-9) return false;
  if (std::isnan(u_min) || std::isnan(u_max) || !(u_min < u_max)) return false;
  auto copy = [](std::span<const double> src, std::vector<double>& dst, std::size_t& n) {
    n = src.size();
    std::fill(dst.begin(), dst.end(), 0.0);
    std::copy(src.begin(), src.end(), dst.begin());
  };
  copy(R, R_, nR_);
  copy(S, S_, nS_);
  copy(T, T_, nT_);
  copy(A_aw, Aaw_, nA_);
  u_min_ = u_min;
  u_max_ = u_max;
  return true;
}

bool Rst::set_parameters(const design::RstPolynomials& p) noexcept { return load(p); }

bool Rst::set_coefficients(std::span<const double> R, std::span<const double> S, std::span<const double> T,
                           std::span<const double> A_aw, double u_min, double u_max) noexcept {
  return load(R, S, T, A_aw, u_min, u_max);
}

void Rst::push(std::vector<double>& h, double v) noexcept {
  std::copy_backward(h.begin(), h.end() - 1, h.end());
  h[0] = v;
}

void Rst::reset(double u0, double r0, double y0) noexcept {
  std::fill(r_hist_.begin(), r_hist_.end(), r0);
  std::fill(y_hist_.begin(), y_hist_.end(), y0);
  std::fill(u_hist_.begin(), u_hist_.end(), u0);
  std::fill(v_hist_.begin(), v_hist_.end(), u0);
  saturated_ = false;
}

double Rst::step(double r, double y) noexcept {
  if (!std::isfinite(r) || !std::isfinite(y)) {
    ++rejected_inputs_;
    return u_hist_[0];
  }
  // Histories hold k-1, k-2, ... before the push; (2.76) uses past u and ū only.
  double v = 0.0;
  const std::size_t n_past = std::max(nA_, nR_);
  for (std::size_t i = 1; i < n_past; ++i) {
    const double a = i < nA_ ? Aaw_[i] : 0.0;
    const double rr = i < nR_ ? R_[i] : 0.0;
    v += (a - rr) * u_hist_[i - 1] - a * v_hist_[i - 1];
  }
  push(r_hist_, r);
  push(y_hist_, y);
  for (std::size_t i = 0; i < nT_; ++i) v += T_[i] * r_hist_[i];
  for (std::size_t i = 0; i < nS_; ++i) v -= S_[i] * y_hist_[i];
  if (!std::isfinite(v)) {
    ++rejected_inputs_;
    v = u_hist_[0];
  }
  const double u = std::clamp(v, u_min_, u_max_);  // (2.77)
  saturated_ = u != v;
  if (saturated_) ++saturation_count_;
  push(u_hist_, u);
  push(v_hist_, v);
  return u;
}

}  // namespace fesctl::control
