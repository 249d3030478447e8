#include "fesctl/control/repetitive_rst.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::control {

namespace {

bool finite(const RepetitiveRstLaw::Filter& f) noexcept {
  if (f.n > RepetitiveRstLaw::kMaxTaps) return false;
  for (std::size_t i = 0; i < f.n; ++i)
    if (!std::isfinite(f.c[i])) return false;
  return true;
}

constexpr std::size_t kSignals = 7;
static_assert(RepetitiveRstLaw::kMaxTaps % 4 == 0, "filters are padded to multiples of 4");

}  // namespace

RepetitiveRst::RunFilter RepetitiveRst::runnable(const RepetitiveRstLaw::Filter& f) noexcept {
  RunFilter out;
  if (f.n == 0) return out;
  out.c0 = f.c[0];
  out.width = (f.n - 1 + 3) / 4 * 4;
  for (std::size_t i = 1; i < f.n; ++i) out.rev[out.width - i] = f.c[i];
  return out;
}

double RepetitiveRst::past(const RunFilter& f, const double* newest) noexcept {
  const double* s = newest - static_cast<std::ptrdiff_t>(f.width);  // s[w - i] = s(k - i)
  const double* c = f.rev.data();
  double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
  for (std::size_t j = 0; j < f.width; j += 4) {
    a0 += c[j] * s[j];
    a1 += c[j + 1] * s[j + 1];
    a2 += c[j + 2] * s[j + 2];
    a3 += c[j + 3] * s[j + 3];
  }
  return (a0 + a1) + (a2 + a3);
}

void RepetitiveRst::load(const RepetitiveRstLaw& law) noexcept {
  law_ = law;
  t1_ = runnable(law.t1);
  s1_ = runnable(law.s1);
  bp_ = runnable(law.bp);
  g_ = runnable(law.g);
  a_ = runnable(law.a);
  z2e_ = runnable(law.z2_e);
}

bool RepetitiveRst::usable(const RepetitiveRstLaw& l, int max_period) noexcept {
  for (const auto* f : {&l.t1, &l.s1, &l.bp, &l.g, &l.a, &l.qc, &l.z2_e})
    if (!finite(*f)) return false;
  if (l.a.n > 0 && l.a.c[0] != 0.0) return false;
  if (l.g.n == 0 || std::abs(l.g.c[0] - 1.0) > 1e-9) return false;  // R monic, as control::Rst
  if (l.qc.n == 0 || l.qc.n > RepetitiveRstLaw::kMaxTaps / 2) return false;
  if (l.period_samples < 2 || l.period_samples > max_period) return false;
  if (l.delay_z1 < 1 || l.delay_z1 > l.period_samples || l.delay_z2 < 0 || l.delay_z2 > l.delay_z1)
    return false;
  return !std::isnan(l.u_min) && !std::isnan(l.u_max) && l.u_min < l.u_max;
}

RepetitiveRst::RepetitiveRst(const RepetitiveRstLaw& law, int max_period_samples)
    : law_(law), max_period_(max_period_samples == 0 ? law.period_samples : max_period_samples) {
  if (max_period_samples != 0 && max_period_samples < law.period_samples) {
    throw std::invalid_argument(
        "RepetitiveRst: max_period_samples = " + std::to_string(max_period_samples) +
        " is smaller than the law's period_samples = " + std::to_string(law.period_samples));
  }
  if (!usable(law, max_period_)) {
    throw std::invalid_argument(
        "RepetitiveRst: the law (period_samples = " + std::to_string(law.period_samples) + ", delays " +
        std::to_string(law.delay_z1) + "/" + std::to_string(law.delay_z2) + ", u in [" +
        std::to_string(law.u_min) + ", " + std::to_string(law.u_max) +
        "]) is not usable: non-finite coefficients, bad delays or limits");
  }
  cap_ = std::bit_ceil(static_cast<std::size_t>(max_period_) + 5 * RepetitiveRstLaw::kMaxTaps / 2 + 1);
  mask_ = cap_ - 1;
  ring_.assign(kSignals * 2 * cap_, 0.0);
  double* base = ring_.data();
  r_ = base;
  y_ = base + 2 * cap_;
  u_ = base + 4 * cap_;
  du_ = base + 6 * cap_;
  e1_ = base + 8 * cap_;
  w_ = base + 10 * cap_;
  z2_ = base + 12 * cap_;
  load(law);
}

bool RepetitiveRst::set_law(const RepetitiveRstLaw& law) noexcept {
  if (!usable(law, max_period_)) return false;
  const bool same = law_.same_signal_filters(law);
  load(law);
  if (!same) recompute_signals();
  return true;
}

void RepetitiveRst::recompute_signals() noexcept {
  // e1 of the samples whose r, y taps are all in the ring, then w, z2 of those whose e1 taps
  // are; capacity >= N_max + 2.5 kMaxTaps + 1 makes every sample a delay tap can reach exact
  // (Q_c reads w up to kMaxTaps/2 - 1 samples beyond L).
  const std::size_t T = RepetitiveRstLaw::kMaxTaps;
  for (std::size_t back = cap_ - T; back-- > 0;) {
    const std::size_t slot = (pos_ - back) & mask_;
    put(e1_, slot, apply(t1_, r_ + slot + cap_) - apply(s1_, y_ + slot + cap_));
  }
  for (std::size_t back = cap_ - 2 * T; back-- > 0;) {
    const std::size_t slot = (pos_ - back) & mask_;
    put(z2_, slot, apply(z2e_, e1_ + slot + cap_));
    put(w_, slot, apply(g_, u_ + slot + cap_) - apply(bp_, e1_ + slot + cap_));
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
  std::fill_n(du_, n, 0.0);
  std::fill_n(e1_, n, e1);
  std::fill_n(z2_, n, sum(law_.z2_e) * e1);
  std::fill_n(w_, n, sum(law_.g) * u0 - sum(law_.bp) * e1);
  v_last_ = u0;
  saturated_ = false;
}

double RepetitiveRst::step(double r, double y) noexcept {
  if (!std::isfinite(r) || !std::isfinite(y)) {
    ++rejected_inputs_;
    return output();
  }
  const std::size_t slot = (pos_ + 1) & mask_;
  const std::size_t now = slot + cap_;  // s[now - i] = s(k - i) for i < cap_
  // Everything from samples k-1 and older first (independent of r(k), y(k)).
  const double e1_past = past(t1_, r_ + now) - past(s1_, y_ + now);
  const double z2_past = past(z2e_, e1_ + now);
  const double w_past_u = past(g_, u_ + now);
  const double bp_past = past(bp_, e1_ + now);
  const std::size_t L = static_cast<std::size_t>(law_.delay_z1), d = static_cast<std::size_t>(law_.delay_z2);
  const double* w_at_L = w_ + now - L;  // Q_c w(k - L): the plug-in's memory of one period
  double rep = 0.0;
  for (std::size_t j = 0; j < law_.qc.n; ++j) rep += law_.qc.c[j] * w_at_L[-static_cast<std::ptrdiff_t>(j)];
  const double v_past = past(a_, du_ + now) + rep + (d > 0 ? z2_[now - d] : 0.0);
  // The newest samples.
  put(r_, slot, r);
  put(y_, slot, y);
  const double e1 = e1_past + (t1_.c0 * r - s1_.c0 * y);  // e1 = T1 r - S1 y (2.70)-(2.72)
  put(e1_, slot, e1);
  const double z2 = z2_past + z2e_.c0 * e1;  // plug-in numerator B_rc (2.66)
  put(z2_, slot, z2);
  const double w_past = w_past_u - (bp_past + bp_.c0 * e1);  // w(k) - g_0 u(k)
  double v = v_past - w_past + (d > 0 ? 0.0 : z2);
  if (!std::isfinite(v)) {
    ++rejected_inputs_;
    v = output();
  }
  const double u = std::clamp(v, law_.u_min, law_.u_max);  // (2.77)
  saturated_ = u != v;
  if (saturated_) ++saturation_count_;
  put(u_, slot, u);
  put(du_, slot, u - v);
  put(w_, slot, g_.c0 * u + w_past);
  v_last_ = v;
  pos_ = slot;
  return u;
}

}  // namespace fesctl::control
