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

// The factors of L = q^-d B S / (A R), each evaluated on its own: the products A R and B S
// lose accuracy near their clustered roots at q = 1 (the integrator and the plant pole; 4e-5
// relative at theta = 1e-3 for M1). B without the delay's leading zeros: q^-d turns L by
// -d theta.
struct LoopFactors {
  std::span<const double> a, r, b, s;
  std::size_t delay = 0;
};

// L, d log L / d theta and the factors' largest |P'/P|^2 at M points z_k = e^{-j theta_k}.
// Every step is a loop over the points, so the compiler evaluates two points per SSE2
// instruction for the grid; each point goes through the same formulas as alone (M = 1).
// Real arithmetic throughout: std::complex division and products (Annex G NaN checks) would
// cost more than the polynomials.
template <std::size_t M>
struct LoopValues {
  std::array<double, M> Lr{}, Li{}, dlog_r{}, dlog_i{}, norm_L{}, slope2{};
};

template <std::size_t M>
struct FactorSlope {
  std::array<double, M> vr{}, vi{};  ///< p(z)
  std::array<double, M> sr{}, si{};  ///< p'/p by theta
};

// Horner for p and p' (by z) at every point, then p'/p by theta: (dp/dz)(-j z) / p.
template <std::size_t M>
void factor_slope(std::span<const double> c, const double* zr, const double* zi, FactorSlope<M>& o) {
  std::array<double, M> dr{}, di{};
  for (std::size_t i = c.size(); i-- > 0;) {
    const double ci = c[i];
    for (std::size_t k = 0; k < M; ++k) {
      const double nr = dr[k] * zr[k] - di[k] * zi[k] + o.vr[k], ni = dr[k] * zi[k] + di[k] * zr[k] + o.vi[k];
      dr[k] = nr;
      di[k] = ni;
      const double wr = o.vr[k] * zr[k] - o.vi[k] * zi[k] + ci, wi = o.vr[k] * zi[k] + o.vi[k] * zr[k];
      o.vr[k] = wr;
      o.vi[k] = wi;
    }
  }
  for (std::size_t k = 0; k < M; ++k) {
    // (-j z) p' = (zi - j zr) (dr + j di)
    const double tr = zi[k] * dr[k] + zr[k] * di[k], ti = zi[k] * di[k] - zr[k] * dr[k];
    const double n = o.vr[k] * o.vr[k] + o.vi[k] * o.vi[k];
    o.sr[k] = (tr * o.vr[k] + ti * o.vi[k]) / n;
    o.si[k] = (ti * o.vr[k] - tr * o.vi[k]) / n;
  }
}

template <std::size_t M>
void loop_values(const LoopFactors& f, const double* zr, const double* zi, LoopValues<M>& out) {
  FactorSlope<M> a, r, b, s;
  factor_slope(f.a, zr, zi, a);
  factor_slope(f.r, zr, zi, r);
  factor_slope(f.b, zr, zi, b);
  factor_slope(f.s, zr, zi, s);
  const double d = static_cast<double>(f.delay);
  for (std::size_t k = 0; k < M; ++k) {
    const double sbi = b.si[k] - d;  // (q^-d B)'/(q^-d B) = B'/B - j d
    out.dlog_r[k] = b.sr[k] + s.sr[k] - a.sr[k] - r.sr[k];
    out.dlog_i[k] = sbi + s.si[k] - a.si[k] - r.si[k];
    // L = z^d b s / (a r)
    double nr = b.vr[k] * s.vr[k] - b.vi[k] * s.vi[k], ni = b.vr[k] * s.vi[k] + b.vi[k] * s.vr[k];
    for (std::size_t j = 0; j < f.delay; ++j) {
      const double t = nr * zr[k] - ni * zi[k];
      ni = nr * zi[k] + ni * zr[k];
      nr = t;
    }
    const double dr = a.vr[k] * r.vr[k] - a.vi[k] * r.vi[k], di = a.vr[k] * r.vi[k] + a.vi[k] * r.vr[k];
    const double nd = dr * dr + di * di;
    out.Lr[k] = (nr * dr + ni * di) / nd;
    out.Li[k] = (ni * dr - nr * di) / nd;
    out.norm_L[k] = out.Lr[k] * out.Lr[k] + out.Li[k] * out.Li[k];
    const double na = a.sr[k] * a.sr[k] + a.si[k] * a.si[k], nr2 = r.sr[k] * r.sr[k] + r.si[k] * r.si[k],
                 nb = b.sr[k] * b.sr[k] + sbi * sbi, ns = s.sr[k] * s.sr[k] + s.si[k] * s.si[k];
    out.slope2[k] = std::max(std::max(na, nr2), std::max(nb, ns));
  }
}

// The grid's points and e^{-j theta} at them: the same for every loop, so computed once.
struct Grid {
  static constexpr int kCells = kCellsPerDecade * kDecades;
  static constexpr std::size_t kPoints = kCells + 1;
  std::array<double, kPoints> theta{}, zr{}, zi{};  ///< z = e^{-j theta} = zr + j zi
  Grid() {
    const double ratio = std::pow(kPi / kThetaLow, 1.0 / kCells);
    double t = kThetaLow;
    for (int i = 0; i <= kCells; ++i) {
      if (i > 0) t = i == kCells ? kPi : t * ratio;
      theta[static_cast<std::size_t>(i)] = t;
      zr[static_cast<std::size_t>(i)] = std::cos(t);
      zi[static_cast<std::size_t>(i)] = -std::sin(t);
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
  LoopFactors f;
  f.a = A_.coefficient_span();
  f.r = R_.coefficient_span();
  f.s = S_.coefficient_span();
  const std::span<const double> bd = Bd_.coefficient_span();
  while (f.delay + 1 < bd.size() && bd[f.delay] == 0.0) ++f.delay;
  f.b = bd.subspan(f.delay);
  struct Core {
    poly::Complex L, dlog;  ///< L and d log L / d theta
    double norm_L = 0.0;
    double slope2 = 0.0;  ///< max over the factors of |P'/P|^2
  };
  auto core_of = [](const auto& v, std::size_t k) {
    Core c;
    c.L = poly::Complex(v.Lr[k], v.Li[k]);
    c.dlog = poly::Complex(v.dlog_r[k], v.dlog_i[k]);
    c.norm_L = v.norm_L[k];
    c.slope2 = v.slope2[k];
    return c;
  };
  auto core = [&](double zr, double zi) {
    LoopValues<1> v;
    loop_values(f, &zr, &zi, v);
    return core_of(v, 0);
  };
  auto peak_of = [](const Core& c) {  // d log|S| / dtheta = -Re(L dlog / (1 + L))
    const double ur = c.L.real() * c.dlog.real() - c.L.imag() * c.dlog.imag(),
                 ui = c.L.real() * c.dlog.imag() + c.L.imag() * c.dlog.real();
    const double wr = 1.0 + c.L.real(), wi = c.L.imag();
    return -(ur * wr + ui * wi) / (wr * wr + wi * wi);
  };
  auto point_of = [&](double theta, const Core& c) {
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
  auto point = [&](double theta) { return point_of(theta, core(std::cos(theta), -std::sin(theta))); };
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
  // The grid's points in one pass (two per SIMD instruction), then its cells one by one.
  const Grid& g = grid();
  LoopValues<Grid::kPoints> grid_values;
  loop_values(f, g.zr.data(), g.zi.data(), grid_values);
  LoopPoint prev = point_of(g.theta[0], core_of(grid_values, 0));
  for (std::size_t i = 1; i < Grid::kPoints; ++i) {
    const LoopPoint next = point_of(g.theta[i], core_of(grid_values, i));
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
