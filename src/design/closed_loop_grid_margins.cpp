// The grid method for the margins and the gain interval (ClosedLoop::margins(grid_points),
// ClosedLoop::gain_interval(grid_points)): the second method the exact crossings of
// closed_loop_margins.cpp are tested against, and the method for loops of high degree.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "fesctl/design/closed_loop.hpp"

namespace fesctl::design {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
}  // namespace

Margins ClosedLoop::margins(int grid_points) const {
  const double w_nyq = kPi / Ts_s_;
  const int n = std::max(grid_points, 16);
  const double w_lo = w_nyq * 1e-5;
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) w[i] = w_lo * std::pow(w_nyq / w_lo, static_cast<double>(i) / (n - 1));
  w.back() = w_nyq;
  std::vector<poly::Complex> L(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) L[i] = loop(w[i]);

  Margins m;
  m.gain = kInf;
  m.phase_deg = kInf;
  m.delay_s = kInf;
  auto bisect = [&](double a, double b, auto&& f) {
    double fa = f(a);
    for (int it = 0; it < 60; ++it) {
      const double c = 0.5 * (a + b);
      const double fc = f(c);
      if ((fc < 0) == (fa < 0)) {
        a = c;
        fa = fc;
      } else {
        b = c;
      }
    }
    return 0.5 * (a + b);
  };
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    // Phase crossover: Im L changes sign while Re L < 0 (2.16).
    const double i0 = L[i].imag(), i1 = L[i + 1].imag();
    if ((i0 < 0) != (i1 < 0) && (L[i].real() < 0 || L[i + 1].real() < 0)) {
      const double wc = bisect(w[i], w[i + 1], [&](double x) { return loop(x).imag(); });
      const poly::Complex lc = loop(wc);
      // Reject brackets where Im L changed sign through a pole of L on the unit circle
      // (e.g. the harmonics of a repetitive controller with Q = 1).
      const double bracket = std::max(std::abs(L[i]), std::abs(L[i + 1]));
      if (lc.real() < 0 && std::abs(lc.imag()) <= 1e-6 * std::abs(lc) + 1e-300 &&
          std::abs(lc) <= 10.0 * bracket) {
        const double g = 1.0 / std::abs(lc);
        if (g < m.gain) {
          m.gain = g;
          m.w_phase_crossover_rad_s = wc;
        }
      }
    }
    // Gain crossover: |L| - 1 changes sign (2.17)-(2.18).
    const double m0 = std::abs(L[i]) - 1.0, m1 = std::abs(L[i + 1]) - 1.0;
    if ((m0 < 0) != (m1 < 0)) {
      const double wc = bisect(w[i], w[i + 1], [&](double x) { return std::abs(loop(x)) - 1.0; });
      double pm = kPi + std::arg(loop(wc));
      if (pm > kPi) pm -= 2.0 * kPi;
      const double pm_deg = pm * 180.0 / kPi;
      if (pm_deg < m.phase_deg) {
        m.phase_deg = pm_deg;
        m.w_gain_crossover_rad_s = wc;
      }
      // Delay margin: the extra lag that brings L(w_gc) onto -1, (pi + arg L) mod 2 pi, over w_gc.
      double lag = std::fmod(kPi + std::arg(loop(wc)), 2.0 * kPi);
      if (lag < 0) lag += 2.0 * kPi;
      m.delay_s = std::min(m.delay_s, lag / wc);
    }
  }
  // A loop that is real and negative exactly at the Nyquist frequency crosses there.
  const poly::Complex ln = L.back();
  if (ln.real() < 0 && std::abs(ln.imag()) <= 1e-9 * std::abs(ln) && 1.0 / std::abs(ln) < m.gain) {
    m.gain = 1.0 / std::abs(ln);
    m.w_phase_crossover_rad_s = w_nyq;
  }
  // s_m = max |S| (2.20): grid maximum refined by golden-section search.
  std::size_t imax = 0;
  double smax = 0.0;
  auto sens = [&](double x) { return std::abs(1.0 / (1.0 + loop(x))); };
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double s = std::abs(1.0 / (1.0 + L[i]));
    if (s > smax) {
      smax = s;
      imax = i;
    }
  }
  double a = w[imax > 0 ? imax - 1 : 0], b = w[std::min(imax + 1, w.size() - 1)];
  const double gr = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 60 && b - a > 1e-12 * b; ++it) {
    const double c = b - gr * (b - a), d = a + gr * (b - a);
    if (sens(c) > sens(d))
      b = d;
    else
      a = c;
  }
  const double wr = 0.5 * (a + b);
  if (sens(wr) > smax) {
    smax = sens(wr);
    m.w_max_sensitivity_rad_s = wr;
  } else {
    m.w_max_sensitivity_rad_s = w[imax];
  }
  m.max_sensitivity = smax;
  const GainInterval gi = gain_interval(4096);
  m.gain_lower = gi.lower;
  m.gain_upper = gi.upper;
  m.open_loop_unstable_poles = gi.open_loop_unstable_poles;
  // With a lower limit the gain margin is the factor the gain may change by either way.
  if (gi.stable_at_unity && gi.lower > 0.0) m.gain = std::min(gi.upper, 1.0 / gi.lower);
  return m;
}

GainInterval ClosedLoop::gain_interval(int grid_points) const {
  // The contour |z| = rho, just outside the unit circle: poles of L on the circle
  // (integrators, repetitive harmonics) lie inside it and count as stable open-loop poles.
  constexpr double kRho = 1.0 + 1e-7;
  auto L = [&](double theta) { return loop_on_circle(theta, kRho); };
  auto L_unit = [&](double theta) { return loop_on_circle(theta, 1.0); };
  GainInterval out;
  for (const poly::Complex& r : AR_.trimmed(1e-14).roots())
    out.open_loop_unstable_poles += std::abs(r) >= kRho ? 1 : 0;

  // Negative-real-axis crossings of L over theta in [0, pi] (L is real at both ends).
  const int kGrid = std::max(grid_points, 16);
  std::vector<double> theta(kGrid + 1);
  std::vector<poly::Complex> Lg(theta.size());
  for (int i = 0; i <= kGrid; ++i) {
    theta[i] = kPi * i / kGrid;
    Lg[i] = L(theta[i]);
  }
  std::vector<double> crossing_gains;
  auto add_crossing = [&](poly::Complex l) {
    if (l.real() < 0.0 && std::isfinite(l.real())) crossing_gains.push_back(-1.0 / l.real());
  };
  for (const int i : {0, kGrid}) {  // L is real at theta = 0 and pi: on the unit circle where finite
    const poly::Complex lu = L_unit(theta[i]);
    add_crossing(std::isfinite(std::abs(lu)) ? lu : Lg[i]);
  }
  for (int i = 0; i < kGrid; ++i) {
    if ((Lg[i].imag() < 0.0) == (Lg[i + 1].imag() < 0.0)) continue;
    double a = theta[i], b = theta[i + 1];
    const bool a_negative = Lg[i].imag() < 0.0;
    for (int it = 0; it < 60; ++it) {
      const double c = 0.5 * (a + b);
      if ((L(c).imag() < 0.0) == a_negative)
        a = c;
      else
        b = c;
    }
    poly::Complex lc = L(0.5 * (a + b));
    // a sign change through a pole of L is no crossing
    if (!(std::abs(lc) <= 10.0 * std::max(std::abs(Lg[i]), std::abs(Lg[i + 1])))) continue;
    // The gain itself from the unit circle (the contour's 1e-7 would shift it by as much),
    // where L is finite at both ends of the grid cell and crosses there too.
    const poly::Complex l0 = L_unit(theta[i]), l1 = L_unit(theta[i + 1]);
    if (std::isfinite(std::abs(l0)) && std::isfinite(std::abs(l1)) &&
        (l0.imag() < 0.0) != (l1.imag() < 0.0)) {
      double a1 = theta[i], b1 = theta[i + 1];
      const bool a1_negative = l0.imag() < 0.0;
      for (int it = 0; it < 60; ++it) {
        const double c = 0.5 * (a1 + b1);
        if ((L_unit(c).imag() < 0.0) == a1_negative)
          a1 = c;
        else
          b1 = c;
      }
      lc = L_unit(0.5 * (a1 + b1));
    }
    add_crossing(lc);
  }
  std::sort(crossing_gains.begin(), crossing_gains.end());

  // Counterclockwise winding of 1 + k L around 0 over the full circle: twice the argument
  // change over [0, pi] (conjugate symmetry), followed finely enough that no step exceeds pi/8.
  auto winding = [&](double k) {
    double total = 0.0;
    auto F = [&](double t) { return 1.0 + k * L(t); };
    std::function<double(double, double, poly::Complex, poly::Complex, int)> segment =
        [&](double t0, double t1, poly::Complex f0, poly::Complex f1, int depth) -> double {
      const double step = std::arg(f1 / f0);
      if (std::abs(step) < kPi / 8.0 || depth > 40) return step;
      const double tm = 0.5 * (t0 + t1);
      const poly::Complex fm = F(tm);
      return segment(t0, tm, f0, fm, depth + 1) + segment(tm, t1, fm, f1, depth + 1);
    };
    for (int i = 0; i < kGrid; ++i)
      total += segment(theta[i], theta[i + 1], 1.0 + k * Lg[i], 1.0 + k * Lg[i + 1], 0);
    return static_cast<int>(std::lround(total / kPi));
  };
  auto stable_at = [&](double k) { return winding(k) == out.open_loop_unstable_poles; };

  // The crossing gains split k > 0 into cells; the winding is constant inside each. The
  // interval is the cell that holds k = 1 joined with its stable neighbours (a crossing
  // where the winding does not change bounds nothing), each cell tested at one point.
  crossing_gains.erase(std::unique(crossing_gains.begin(), crossing_gains.end(),
                                   [](double x, double y) { return std::abs(x - y) <= 1e-12 * y; }),
                       crossing_gains.end());
  const std::size_t cells = crossing_gains.size() + 1;  // cell i: (g[i-1], g[i]), g[-1] = 0, g[n] = inf
  auto cell_low = [&](std::size_t i) { return i == 0 ? 0.0 : crossing_gains[i - 1]; };
  auto cell_high = [&](std::size_t i) { return i + 1 == cells ? kInf : crossing_gains[i]; };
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

}  // namespace fesctl::design
