// Margins and gain interval of ClosedLoop from the crossings themselves (see closed_loop.hpp).
// With theta = w Ts and L = q^-d B S / (A R), the evaluator gives L(e^{j theta}) and its
// logarithmic slope L'/L = B'/B - j d + S'/S - A'/A - R'/R (each factor by Horner with its
// derivative; B without the delay's leading zeros), hence
//   log|L|           slope Re(L'/L)                 zero at a gain crossover (2.17)
//   sin(arg L)       slope cos(arg L) Im(L'/L)      zero at a phase crossover (2.16)
//   d log|S|/dtheta  = -Re(L L'/L / (1 + L))        + to - at a peak of |S| (2.20)
// on a coarse logarithmic grid. A cell is halved (up to ten times) while it is wider than
// |P/P'| of a factor at one of its ends (about the distance to the factor's nearest root: a
// pole or zero of L near the unit circle turns L within that distance) or while the cubic
// through its end values and slopes could hide a pair of crossings; so a narrow resonance the
// grid would step over is still bracketed. Each bracket is solved by Newton's method kept
// inside it.
// The acceptance rules are those of the grid method (closed_loop_grid_margins.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

#include "fesctl/design/closed_loop.hpp"
#include "fesctl/poly/schur_cohn.hpp"

namespace fesctl::design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kRho = 1.0 + 1e-7;       // the winding contour of the grid method
constexpr double kThetaLow = kPi * 1e-5;  // the grid method's lowest frequency, 1e-5 pi/Ts
constexpr int kCellsPerDecade = 16;
constexpr int kDecades = 5;
constexpr int kMaxSplits = 10;
constexpr int kMaxDegree = poly::kSchurCohnMaxDegree;  // the loop polynomials must fit its workspace

struct ValueAndSlope {
  double vr = 0.0, vi = 0.0;  ///< p(z)
  double dr = 0.0, di = 0.0;  ///< p'(z) (by z, not yet by theta)
};

// Horner for p and p' in real arithmetic: the products of std::complex carry a NaN check
// (Annex G) per multiply on the critical path; the formulas are the same.
ValueAndSlope horner(std::span<const double> c, double zr, double zi) {
  ValueAndSlope o;
  for (std::size_t i = c.size(); i-- > 0;) {
    const double nr = o.dr * zr - o.di * zi + o.vr, ni = o.dr * zi + o.di * zr + o.vi;
    o.dr = nr;
    o.di = ni;
    const double wr = o.vr * zr - o.vi * zi + c[i], wi = o.vr * zi + o.vi * zr;
    o.vr = wr;
    o.vi = wi;
  }
  return o;
}

// p'/p by theta at z = e^{-j theta}: (dp/dz)(-j z) / p.
poly::Complex log_slope(const ValueAndSlope& p, double zr, double zi) {
  // (-j z) p' = (zi - j zr) (dr + j di)
  const double sr = zi * p.dr + zr * p.di, si = zi * p.di - zr * p.dr;
  const double n = p.vr * p.vr + p.vi * p.vi;
  return {(sr * p.vr + si * p.vi) / n, (si * p.vr - sr * p.vi) / n};
}

// The grid's points and e^{-j theta} at them: the same for every loop, so computed once.
struct Grid {
  static constexpr int kCells = kCellsPerDecade * kDecades;
  std::array<double, kCells + 1> theta{}, cos_theta{}, sin_theta{};
  Grid() {
    const double ratio = std::pow(kPi / kThetaLow, 1.0 / kCells);
    double t = kThetaLow;
    for (int i = 0; i <= kCells; ++i) {
      if (i > 0) t = i == kCells ? kPi : t * ratio;
      theta[static_cast<std::size_t>(i)] = t;
      cos_theta[static_cast<std::size_t>(i)] = std::cos(t);
      sin_theta[static_cast<std::size_t>(i)] = std::sin(t);
    }
  }
};

const Grid& grid() {
  static const Grid g;
  return g;
}

struct LoopPoint {
  double theta = 0.0;
  double abs_L = 0.0;
  double gain = 0.0, gain_slope = 0.0;    ///< log|L|
  double phase = 0.0, phase_slope = 0.0;  ///< sin(arg L)
  double peak = 0.0;                      ///< d log|S| / dtheta
  /// min over A, R, q^-d B, S of |P / P'|: about the distance to the nearest root of a factor
  /// (a pole or zero of L; the delay counts as turning L at the rate d), the scale on which L
  /// may turn.
  double root_distance = 0.0;
};

// True when the cubic Hermite interpolant of f on [0, h] changes sign inside although f has one
// sign at both ends (a pair of crossings the grid could step over).
bool may_hide_pair(double f0, double d0, double f1, double d1, double h) {
  if (!(std::isfinite(f0) && std::isfinite(f1) && std::isfinite(d0) && std::isfinite(d1))) return false;
  if ((f0 < 0.0) != (f1 < 0.0)) return false;
  const double c1 = h * d0, c2 = -3.0 * f0 - 2.0 * h * d0 + 3.0 * f1 - h * d1,
               c3 = 2.0 * f0 + h * d0 - 2.0 * f1 + h * d1;
  auto crosses_at = [&](double t) {
    if (!(t > 0.0 && t < 1.0)) return false;
    const double p = f0 + t * (c1 + t * (c2 + t * c3));
    return (p < 0.0) != (f0 < 0.0);
  };
  // p'(t) = c1 + 2 c2 t + 3 c3 t^2
  const double qa = 3.0 * c3, qb = 2.0 * c2, qc = c1;
  if (std::abs(qa) <= 1e-300) return qb != 0.0 && crosses_at(-qc / qb);
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc < 0.0) return false;
  const double sq = std::sqrt(disc);
  return crosses_at((-qb + sq) / (2.0 * qa)) || crosses_at((-qb - sq) / (2.0 * qa));
}

// Newton's method inside [lo, hi] where f changes sign; f(theta) -> {value, slope}. It stops
// when the step is below an ulp of theta, or when a Newton step no longer halves |f|: f is then
// at the rounding floor of its evaluation (about 1e-10 of log|L| near the clustered roots at
// q = 1 for M1), where further steps only wander inside the floor's band; the point with the
// smallest |f| is returned.
template <class F>
double solve_bracketed(double lo, double hi, double f_lo, double f_hi, F&& f) {
  const bool lo_negative = f_lo < 0.0;
  double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);  // start from the chord
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  double best_x = x, best_v = kInf;
  bool newton_step = false;
  for (int it = 0; it < 100; ++it) {
    const auto [v, d] = f(x);
    if (v == 0.0) return x;
    const double abs_v = std::abs(v);
    if (newton_step && abs_v > 0.5 * best_v && std::abs(x - best_x) <= 1e-8 * x)
      return abs_v < best_v ? x : best_x;
    if (abs_v < best_v) {
      best_v = abs_v;
      best_x = x;
    }
    if ((v < 0.0) == lo_negative)
      lo = x;
    else
      hi = x;
    const double step = v / d;
    if (std::abs(step) <= 2.0 * kEps * x) return x;
    double next = x - step;
    newton_step = next > lo && next < hi;
    if (!newton_step) next = 0.5 * (lo + hi);
    if (hi - lo <= 2.0 * kEps * hi) return next;
    x = next;
  }
  return best_x;
}

// The Illinois variant of regula falsi for a function without a slope, to 1e-10 relative: |S|
// is flat at its peak, so its value is exact long before its place is.
template <class F>
double solve_illinois(double lo, double hi, double f_lo, double f_hi, F&& f) {
  int side = 0;
  for (int it = 0; it < 200 && hi - lo > 1e-10 * hi; ++it) {
    const double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double m = (x > lo && x < hi) ? x : 0.5 * (lo + hi);
    const double v = f(m);
    if (v == 0.0) return m;
    if ((v < 0.0) == (f_lo < 0.0)) {
      lo = m;
      f_lo = v;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = m;
      f_hi = v;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

struct ClosedLoop::Crossings {
  static constexpr int kMax = 256;
  std::array<double, kMax> gain{};   ///< theta of the gain crossovers
  std::array<double, kMax> phase{};  ///< theta where L crosses the real axis (no pole of L)
  std::array<double, kMax> peak{};   ///< theta of the local maxima of |S|
  int n_gain = 0, n_phase = 0, n_peak = 0;
  bool overflow = false;
  void add(std::array<double, kMax>& list, int& n, double theta) {
    if (n < kMax)
      list[n++] = theta;
    else
      overflow = true;
  }
};

bool ClosedLoop::find_crossings(Crossings& out) const {
  if (AR_.size() > kMaxDegree + 1 || BS_.size() > kMaxDegree + 1) return false;
  // Each factor on its own: the products A R and B S lose accuracy near their clustered roots
  // at q = 1 (the integrator and the plant pole; 4e-5 relative at theta = 1e-3 for M1). The
  // delay's leading zeros of q^-d B are not evaluated: q^-d turns L by -d theta.
  const std::span<const double> a_c = A_.coefficient_span(), r_c = R_.coefficient_span(),
                                s_c = S_.coefficient_span(), bd = Bd_.coefficient_span();
  std::size_t delay = 0;
  while (delay + 1 < bd.size() && bd[delay] == 0.0) ++delay;
  const std::span<const double> b_c = bd.subspan(delay);
  const double d = static_cast<double>(delay);
  // Real arithmetic throughout: std::complex division and abs (Annex G, hypot) would cost more
  // than the polynomials.
  struct Core {
    poly::Complex L, dlog;  ///< L and d log L / d theta
    double norm_L = 0.0;
    double slope2 = 0.0;  ///< max over the factors of |P'/P|^2
  };
  auto core = [&](double zr, double zi) {
    const ValueAndSlope a = horner(a_c, zr, zi), r = horner(r_c, zr, zi), b = horner(b_c, zr, zi),
                        s = horner(s_c, zr, zi);
    poly::Complex sb = log_slope(b, zr, zi);
    sb = poly::Complex(sb.real(), sb.imag() - d);  // (q^-d B)'/(q^-d B)
    const poly::Complex ss = log_slope(s, zr, zi), sa = log_slope(a, zr, zi), sr = log_slope(r, zr, zi);
    Core c;
    c.dlog = sb + ss - sa - sr;
    // L = z^d b s / (a r)
    double nr = b.vr * s.vr - b.vi * s.vi, ni = b.vr * s.vi + b.vi * s.vr;
    for (std::size_t k = 0; k < delay; ++k) {
      const double t = nr * zr - ni * zi;
      ni = nr * zi + ni * zr;
      nr = t;
    }
    const double dr = a.vr * r.vr - a.vi * r.vi, di = a.vr * r.vi + a.vi * r.vr;
    const double nd = dr * dr + di * di;
    c.L = poly::Complex((nr * dr + ni * di) / nd, (ni * dr - nr * di) / nd);
    c.norm_L = std::norm(c.L);
    c.slope2 = std::max(std::max(std::norm(sa), std::norm(sr)), std::max(std::norm(sb), std::norm(ss)));
    return c;
  };
  auto peak_of = [](const Core& c) {  // d log|S| / dtheta = -Re(L dlog / (1 + L))
    const double ur = c.L.real() * c.dlog.real() - c.L.imag() * c.dlog.imag(),
                 ui = c.L.real() * c.dlog.imag() + c.L.imag() * c.dlog.real();
    const double wr = 1.0 + c.L.real(), wi = c.L.imag();
    return -(ur * wr + ui * wi) / (wr * wr + wi * wi);
  };
  auto point_at = [&](double theta, double zr, double zi) {
    const Core c = core(zr, zi);
    LoopPoint p;
    p.theta = theta;
    p.abs_L = std::sqrt(c.norm_L);
    p.gain = 0.5 * std::log(c.norm_L);
    p.gain_slope = c.dlog.real();
    p.phase = c.L.imag() / p.abs_L;
    p.phase_slope = c.L.real() / p.abs_L * c.dlog.imag();
    p.peak = peak_of(c);
    p.root_distance = 1.0 / std::sqrt(c.slope2);
    return p;
  };
  auto point = [&](double theta) { return point_at(theta, std::cos(theta), -std::sin(theta)); };
  auto gain_fn = [&](double t) {
    const Core c = core(std::cos(t), -std::sin(t));
    return std::pair{0.5 * std::log(c.norm_L), c.dlog.real()};
  };
  auto phase_fn = [&](double t) {
    const Core c = core(std::cos(t), -std::sin(t));
    const double abs_L = std::sqrt(c.norm_L);
    return std::pair{c.L.imag() / abs_L, c.L.real() / abs_L * c.dlog.imag()};
  };
  auto peak_fn = [&](double t) { return peak_of(core(std::cos(t), -std::sin(t))); };
  auto abs_L_at = [&](double t) { return std::sqrt(core(std::cos(t), -std::sin(t)).norm_L); };

  auto cell = [&](auto&& self, const LoopPoint& p0, const LoopPoint& p1, int depth) -> void {
    const double h = p1.theta - p0.theta;
    const bool near_root = h > std::min(p0.root_distance, p1.root_distance);
    if (depth < kMaxSplits &&
        (near_root || may_hide_pair(p0.gain, p0.gain_slope, p1.gain, p1.gain_slope, h) ||
         may_hide_pair(p0.phase, p0.phase_slope, p1.phase, p1.phase_slope, h))) {
      const LoopPoint pm = point(0.5 * (p0.theta + p1.theta));
      self(self, p0, pm, depth + 1);
      self(self, pm, p1, depth + 1);
      return;
    }
    if ((p0.gain < 0.0) != (p1.gain < 0.0))
      out.add(out.gain, out.n_gain, solve_bracketed(p0.theta, p1.theta, p0.gain, p1.gain, gain_fn));
    // A sign change in a cell that still holds a root of a factor after the last split is a
    // pole or zero of L on the unit circle (e.g. the internal model of S_d), no crossing.
    const bool singular =
        depth == kMaxSplits && near_root && h > std::max(p0.root_distance, p1.root_distance);
    if ((p0.phase < 0.0) != (p1.phase < 0.0) && !singular) {
      const double t = solve_bracketed(p0.theta, p1.theta, p0.phase, p1.phase, phase_fn);
      // a sign change through a pole of L is no crossing (as in the grid method)
      if (abs_L_at(t) <= 10.0 * std::max(p0.abs_L, p1.abs_L)) out.add(out.phase, out.n_phase, t);
    }
    if (p0.peak > 0.0 && p1.peak <= 0.0)
      out.add(out.peak, out.n_peak, solve_illinois(p0.theta, p1.theta, p0.peak, p1.peak, peak_fn));
  };
  const Grid& g = grid();
  LoopPoint prev = point_at(g.theta[0], g.cos_theta[0], -g.sin_theta[0]);
  for (std::size_t i = 1; i < g.theta.size(); ++i) {
    const LoopPoint next = point_at(g.theta[i], g.cos_theta[i], -g.sin_theta[i]);
    cell(cell, prev, next, 0);
    prev = next;
  }
  return !out.overflow;
}

GainInterval ClosedLoop::gain_interval() const {
  Crossings c;
  if (!find_crossings(c)) return gain_interval(4096);
  return gain_interval_from_crossings(
      std::span<const double>(c.phase.data(), static_cast<std::size_t>(c.n_phase)));
}

GainInterval ClosedLoop::gain_interval_from_crossings(std::span<const double> theta) const {
  const std::span<const double> a = AR_.coefficient_span(), b = BS_.coefficient_span();
  GainInterval out;
  const int outside = poly::roots_outside(a, kRho);
  if (outside >= 0) {
    out.open_loop_unstable_poles = outside;
  } else {  // a root on the contour: count as the grid method does
    for (const poly::Complex& r : AR_.trimmed(1e-14).roots())
      out.open_loop_unstable_poles += std::abs(r) >= kRho ? 1 : 0;
  }
  std::array<double, Crossings::kMax + 2> gains{};
  std::size_t n_gains = 0;
  auto add_crossing = [&](poly::Complex l) {
    if (l.real() < 0.0 && std::isfinite(l.real()) && n_gains < gains.size())
      gains[n_gains++] = -1.0 / l.real();
  };
  for (const double t : {0.0, kPi}) {  // L is real at theta = 0 and pi: on the unit circle where finite
    const poly::Complex lu = loop_on_circle(t, 1.0);
    add_crossing(std::isfinite(std::abs(lu)) ? lu : loop_on_circle(t, kRho));
  }
  for (const double t : theta) add_crossing(loop_on_circle(t, 1.0));
  const auto end = gains.begin() + static_cast<std::ptrdiff_t>(n_gains);
  std::sort(gains.begin(), end);
  n_gains = static_cast<std::size_t>(
      std::unique(gains.begin(), end, [](double x, double y) { return std::abs(x - y) <= 1e-12 * y; }) -
      gains.begin());

  // Stable at k: no root of A R + k B S outside the contour.
  auto stable_at = [&](double k) {
    std::array<double, kMaxDegree + 1> p{};
    const std::size_t n = std::max(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i) p[i] = (i < a.size() ? a[i] : 0.0) + k * (i < b.size() ? b[i] : 0.0);
    const int u = poly::roots_outside(std::span<const double>(p.data(), n), kRho);
    if (u >= 0) return u == 0;
    const poly::Polynomial P(std::vector<double>(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(n)));
    for (const poly::Complex& r : P.trimmed(1e-14).roots())
      if (std::abs(r) >= kRho) return false;
    return true;
  };
  // The crossing gains split k > 0 into cells; the interval is the cell that holds k = 1 joined
  // with its stable neighbours, each tested at one point (as in the grid method).
  const std::size_t cells = n_gains + 1;
  auto cell_low = [&](std::size_t i) { return i == 0 ? 0.0 : gains[i - 1]; };
  auto cell_high = [&](std::size_t i) { return i + 1 == cells ? kInf : gains[i]; };
  auto probe = [&](std::size_t i) {
    const double lo = cell_low(i), hi = cell_high(i);
    if (lo == 0.0) return std::isfinite(hi) ? 0.5 * hi : 1.0;
    if (!std::isfinite(hi)) return 2.0 * lo;
    return std::sqrt(lo * hi);
  };
  std::size_t home = 0;
  while (home + 1 < cells && cell_high(home) <= 1.0) ++home;
  out.stable_at_unity = stable_at(1.0);
  if (!out.stable_at_unity) {
    out.lower = out.upper = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  std::size_t first = home, last = home;
  while (first > 0 && stable_at(probe(first - 1))) --first;
  while (last + 1 < cells && stable_at(probe(last + 1))) ++last;
  out.lower = cell_low(first);
  out.upper = cell_high(last);
  return out;
}

Margins ClosedLoop::margins() const {
  Crossings c;
  if (!find_crossings(c)) return margins(2000);
  Margins m;
  m.gain = kInf;
  m.phase_deg = kInf;
  m.delay_s = kInf;
  for (int i = 0; i < c.n_gain; ++i) {  // (2.17)-(2.18)
    const double wc = c.gain[i] / Ts_s_;
    const poly::Complex lc = loop(wc);
    double pm = kPi + std::arg(lc);
    if (pm > kPi) pm -= 2.0 * kPi;
    const double pm_deg = pm * 180.0 / kPi;
    if (pm_deg < m.phase_deg) {
      m.phase_deg = pm_deg;
      m.w_gain_crossover_rad_s = wc;
    }
    double lag = std::fmod(kPi + std::arg(lc), 2.0 * kPi);
    if (lag < 0) lag += 2.0 * kPi;
    m.delay_s = std::min(m.delay_s, lag / wc);
  }
  for (int i = 0; i < c.n_phase; ++i) {  // (2.16): Im L = 0 with Re L < 0
    const double wc = c.phase[i] / Ts_s_;
    const poly::Complex lc = loop(wc);
    if (lc.real() < 0 && std::abs(lc.imag()) <= 1e-6 * std::abs(lc) + 1e-300) {
      const double g = 1.0 / std::abs(lc);
      if (g < m.gain) {
        m.gain = g;
        m.w_phase_crossover_rad_s = wc;
      }
    }
  }
  const double w_nyq = kPi / Ts_s_;
  const poly::Complex ln = loop(w_nyq);
  if (ln.real() < 0 && std::abs(ln.imag()) <= 1e-9 * std::abs(ln) && 1.0 / std::abs(ln) < m.gain) {
    m.gain = 1.0 / std::abs(ln);
    m.w_phase_crossover_rad_s = w_nyq;
  }
  // s_m = max |S| (2.20): the local maxima and both ends of the band.
  auto sens = [&](double w) { return std::abs(1.0 / (1.0 + loop(w))); };
  m.w_max_sensitivity_rad_s = kThetaLow / Ts_s_;
  m.max_sensitivity = sens(m.w_max_sensitivity_rad_s);
  auto candidate = [&](double w) {
    const double v = sens(w);
    if (v > m.max_sensitivity) {
      m.max_sensitivity = v;
      m.w_max_sensitivity_rad_s = w;
    }
  };
  candidate(w_nyq);
  for (int i = 0; i < c.n_peak; ++i) candidate(c.peak[i] / Ts_s_);

  const GainInterval gi = gain_interval_from_crossings(
      std::span<const double>(c.phase.data(), static_cast<std::size_t>(c.n_phase)));
  m.gain_lower = gi.lower;
  m.gain_upper = gi.upper;
  m.open_loop_unstable_poles = gi.open_loop_unstable_poles;
  // With a lower limit the gain margin is the factor the gain may change by either way.
  if (gi.stable_at_unity && gi.lower > 0.0) m.gain = std::min(gi.upper, 1.0 / gi.lower);
  return m;
}

}  // namespace fesctl::design
