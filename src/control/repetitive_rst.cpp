#include "fesctl/control/repetitive_rst.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::control {

namespace {

// sum_i c_i s(k - i), newest at newest[0], older at newest[-i].
inline double apply(const RepetitiveRstLaw::Filter& f, const double* newest) noexcept {
  double acc = 0.0;
  for (std::size_t i = 0; i < f.n; ++i) acc += f.c[i] * newest[-static_cast<std::ptrdiff_t>(i)];
  return acc;
}

bool finite(const RepetitiveRstLaw::Filter& f) noexcept {
  if (f.n > RepetitiveRstLaw::kMaxTaps) return false;
  for (std::size_t i = 0; i < f.n; ++i)
    if (!std::isfinite(f.c[i])) return false;
  return true;
}

constexpr std::size_t kSignals = 7;

}  // namespace

bool RepetitiveRst::usable(const RepetitiveRstLaw& l, int max_period) noexcept {
  for (const auto* f : {&l.t1, &l.s1, &l.bp, &l.h, &l.a, &l.z1_u, &l.z1_e, &l.z2_e})
    if (!finite(*f)) return false;
  if ((l.h.n > 0 && l.h.c[0] != 0.0) || (l.a.n > 0 && l.a.c[0] != 0.0)) return false;
  if (l.period_samples < 2 || l.period_samples > max_period) return false;
  if (l.delay_z1 < 1 || l.delay_z1 > l.period_samples || l.delay_z2 < 0 || l.delay_z2 > l.delay_z1) return false;
  return !std::isnan(l.u_min) && !std::isnan(l.u_max) && l.u_min < l.u_max;
}

RepetitiveRst::RepetitiveRst(const RepetitiveRstLaw& law, int max_period_samples)
    : law_(law), max_period_(max_period_samples == 0 ? law.period_samples : max_period_samples) {
  if (max_period_samples != 0 && max_period_samples < law.period_samples) {
    throw std::invalid_argument("RepetitiveRst: max_period_samples = " + std::to_string(max_period_samples) +
                                " is smaller than the law's period_samples = " + std::to_string(law.period_samples));
  }
  if (!usable(law, max_period_)) {
    throw std::invalid_argument("RepetitiveRst: the law (period_samples = " + std::to_string(law.period_samples) +
                                ", delays " + std::to_string(law.delay_z1) + "/" + std::to_string(law.delay_z2) +
                                ", u in [" + std::to_string(law.u_min) + ", " + std::to_string(law.u_max) +
                                "]) is not usable: non-finite coefficients, bad delays or limits");
  }
  cap_ = std::bit_ceil(static_cast<std::size_t>(max_period_) + 2 * RepetitiveRstLaw::kMaxTaps + 1);
  mask_ = cap_ - 1;
  ring_.assign(kSignals * 2 * cap_, 0.0);
  double* base = ring_.data();
  r_ = base;
  y_ = base + 2 * cap_;
  u_ = base + 4 * cap_;
  v_ = base + 6 * cap_;
  e1_ = base + 8 * cap_;
  z1_ = base + 10 * cap_;
  z2_ = base + 12 * cap_;
}

bool RepetitiveRst::set_law(const RepetitiveRstLaw& law) noexcept {
  if (!usable(law, max_period_)) return false;
  const bool same = law_.same_signal_filters(law);
  law_ = law;
  if (!same) recompute_signals();
  return true;
}

void RepetitiveRst::recompute_signals() noexcept {
  // e1 of the samples whose r, y taps are all in the ring, then z1, z2 of those whose e1 taps
  // are; capacity >= N_max + 2 kMaxTaps + 1 makes every sample a delay tap can reach exact.
  const std::size_t T = RepetitiveRstLaw::kMaxTaps;
  for (std::size_t back = cap_ - T; back-- > 0;) {
    const std::size_t slot = (pos_ - back) & mask_;
    put(e1_, slot, apply(law_.t1, r_ + slot + cap_) - apply(law_.s1, y_ + slot + cap_));
  }
  for (std::size_t back = cap_ - 2 * T; back-- > 0;) {
    const std::size_t slot = (pos_ - back) & mask_;
    put(z2_, slot, apply(law_.z2_e, e1_ + slot + cap_));
    put(z1_, slot, apply(law_.z1_u, u_ + slot + cap_) - apply(law_.z1_e, e1_ + slot + cap_));
  }
}

void RepetitiveRst::reset(double u0, double r0, double y0) noexcept {
  auto sum = [](const RepetitiveRstLaw::Filter& f) {
    double s = 0.0;
    for (std::size_t i = 0; i < f.n; ++i) s += f.c[i];
    return s;
  };
  const double e1 = sum(law_.t1) * r0 - sum(law_.s1) * y0;
  const std::size_t n = 2 * cap_;
  std::fill_n(r_, n, r0);
  std::fill_n(y_, n, y0);
  std::fill_n(u_, n, u0);
  std::fill_n(v_, n, u0);
  std::fill_n(e1_, n, e1);
  std::fill_n(z2_, n, sum(law_.z2_e) * e1);
  std::fill_n(z1_, n, sum(law_.z1_u) * u0 - sum(law_.z1_e) * e1);
  saturated_ = false;
}

double RepetitiveRst::step(double r, double y) noexcept {
  if (!std::isfinite(r) || !std::isfinite(y)) {
    ++rejected_inputs_;
    return output();
  }
  const std::size_t slot = (pos_ + 1) & mask_;
  const std::size_t now = slot + cap_;  // s[now - i] = s(k - i) for i < cap_
  put(r_, slot, r);
  put(y_, slot, y);
  const double e1 = apply(law_.t1, r_ + now) - apply(law_.s1, y_ + now);  // (2.70)-(2.72)
  put(e1_, slot, e1);
  const double z2 = apply(law_.z2_e, e1_ + now);  // plug-in numerator B_rc (2.66)
  put(z2_, slot, z2);
  // Past u and ū sit at now - i for i >= 1 (h.c[0] = a.c[0] = 0 multiply the stale slot).
  double v = apply(law_.bp, e1_ + now) + apply(law_.h, u_ + now) - apply(law_.a, v_ + now) +
             z1_[now - static_cast<std::size_t>(law_.delay_z1)] + z2_[now - static_cast<std::size_t>(law_.delay_z2)];
  if (!std::isfinite(v)) {
    ++rejected_inputs_;
    v = output();
  }
  const double u = std::clamp(v, law_.u_min, law_.u_max);  // (2.77)
  saturated_ = u != v;
  if (saturated_) ++saturation_count_;
  put(u_, slot, u);
  put(v_, slot, v);
  put(z1_, slot, apply(law_.z1_u, u_ + now) - apply(law_.z1_e, e1_ + now));  // (1 - q^-L Q_c) part of A_rc
  pos_ = slot;
  return u;
}

}  // namespace fesctl::control
