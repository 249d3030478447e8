#include "fesctl/model/frequency_response.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

#include "fesctl/model/vector_math.hpp"

namespace fesctl::model {

namespace {

// Continuous phase (rad) of the factor 1 - r e^{-jx} for x in [0, pi]: principal arg for
// |r| < 1 (the factor stays in Re > 0); for |r| > 1, 1 - r e^{-jx} = e^{-jx} (-r)(1 - e^{jx}/r)
// with 1 - e^{jx}/r in Re > 0. Roots on the circle keep the principal value (a true jump).
// e = e^{jx}, passed in so that the grid's phasors are computed once.
// One root factor (1 - r q^-1) of G, with what does not depend on the frequency computed once.
struct RootFactor {
  explicit RootFactor(Complex root)
      : r(root), inside(std::abs(root) <= 1.0), arg_minus_r(std::arg(-root)), inv_r(1.0 / root) {}
  Complex r;
  bool inside;         ///< |r| <= 1
  double arg_minus_r;  ///< arg(-r)
  Complex inv_r;
};

// Continuous phase of 1 - r e^{-jx} with e = e^{jx}: for |r| <= 1 the argument itself (it
// never winds); outside, -x + arg(-r) + arg(1 - e / r), whose argument does not wind either.
// Returned as offset + atan2(y, x), so that the arctangents of a grid go to atan2_each.
// Products in real arithmetic: std::complex's carry an Annex G NaN check per multiply.
struct PhaseParts {
  double offset, y, x;
};
PhaseParts factor_phase_parts(const RootFactor& f, double x, Complex e) {
  if (f.inside) {  // 1 - r conj(e)
    return {0.0, -(f.r.imag() * e.real() - f.r.real() * e.imag()),
            1.0 - (f.r.real() * e.real() + f.r.imag() * e.imag())};
  }
  // 1 - e inv_r
  const double re = 1.0 - (e.real() * f.inv_r.real() - e.imag() * f.inv_r.imag());
  const double im = -(e.real() * f.inv_r.imag() + e.imag() * f.inv_r.real());
  return {-x + f.arg_minus_r, im, re};
}

// Throws naming the first frequency that is negative, above pi/Ts or not increasing.
void check_grid(const std::vector<double>& omegas, double nyquist) {
  // One branch-free pass (vectorises); the naming pass below runs only when it fails.
  const double top = nyquist * (1.0 + 1e-12);
  bool ok = true;
  double prev = -1.0;
  for (const double w : omegas) {
    ok &= (w >= 0.0) & (w <= top) & (w > prev);  // false for NaN
    prev = w;
  }
  if (ok) return;
  for (std::size_t i = 0; i < omegas.size(); ++i) {
    const double w = omegas[i];
    if (!std::isfinite(w) || w < 0.0 || w > nyquist * (1.0 + 1e-12)) {
      throw std::invalid_argument("frequency_response: omega[" + std::to_string(i) +
                                  "] = " + std::to_string(w) +
                                  " rad/s must lie in [0, pi/Ts = " + std::to_string(nyquist) + "]");
    }
    if (i > 0 && !(w > omegas[i - 1])) {
      throw std::invalid_argument("frequency_response: omega[" + std::to_string(i) +
                                  "] = " + std::to_string(w) + " rad/s is not above the previous frequency");
    }
  }
}

// e^{-j d} for 0 <= d <= kMaxStep by its Taylor series; the first omitted terms,
// d^18/18! and d^19/19!, are below 1e-28 at d = 0.2: no call into the library's sin/cos.
constexpr double kMaxStep = 0.2;
inline void small_rotation(double d, double& c, double& s) {
  const double d2 = d * d;
  // Nested: cos d = 1 - d^2/(1*2) (1 - d^2/(3*4) (1 - ...)), sin d = d (1 - d^2/(2*3) (1 - ...)).
  double cc = 1.0, ss = 1.0;
  cc = 1.0 - d2 * (1.0 / (15.0 * 16.0)) * cc;
  cc = 1.0 - d2 * (1.0 / (13.0 * 14.0)) * cc;
  cc = 1.0 - d2 * (1.0 / (11.0 * 12.0)) * cc;
  cc = 1.0 - d2 * (1.0 / (9.0 * 10.0)) * cc;
  cc = 1.0 - d2 * (1.0 / (7.0 * 8.0)) * cc;
  cc = 1.0 - d2 * (1.0 / (5.0 * 6.0)) * cc;
  cc = 1.0 - d2 * (1.0 / (3.0 * 4.0)) * cc;
  cc = 1.0 - d2 * (1.0 / (1.0 * 2.0)) * cc;
  ss = 1.0 - d2 * (1.0 / (16.0 * 17.0)) * ss;
  ss = 1.0 - d2 * (1.0 / (14.0 * 15.0)) * ss;
  ss = 1.0 - d2 * (1.0 / (12.0 * 13.0)) * ss;
  ss = 1.0 - d2 * (1.0 / (10.0 * 11.0)) * ss;
  ss = 1.0 - d2 * (1.0 / (8.0 * 9.0)) * ss;
  ss = 1.0 - d2 * (1.0 / (6.0 * 7.0)) * ss;
  ss = 1.0 - d2 * (1.0 / (4.0 * 5.0)) * ss;
  ss = 1.0 - d2 * (1.0 / (2.0 * 3.0)) * ss;
  c = cc;
  s = d * ss;
}

// acc = P(q^-1) at the m points q^-1 = qr + j qi by Horner (as Polynomial::evaluate),
// coefficient by coefficient over the points so that the inner loops vectorise.
inline void horner_block(std::span<const double> p, const double* qr, const double* qi, std::size_t m,
                         double* acc_re, double* acc_im) {
  const std::size_t n = p.size();
  const double top = p[n - 1];
  if (n == 1) {
    std::fill(acc_re, acc_re + m, top);
    std::fill(acc_im, acc_im + m, 0.0);
    return;
  }
  const double next = p[n - 2];
  for (std::size_t k = 0; k < m; ++k) {
    acc_re[k] = top * qr[k] + next;
    acc_im[k] = top * qi[k];
  }
  for (std::size_t j = n - 2; j-- > 0;) {
    const double cj = p[j];
    for (std::size_t k = 0; k < m; ++k) {
      const double r = acc_re[k] * qr[k] - acc_im[k] * qi[k] + cj;
      acc_im[k] = acc_re[k] * qi[k] + acc_im[k] * qr[k];
      acc_re[k] = r;
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
// An AVX2/FMA build of the loop beside the baseline one, chosen at load time by the CPU
// (four points per instruction instead of two; products fused with the sums). Not under
// ThreadSanitizer: the loader runs the clone's resolver before the TSan runtime is set up,
// and the instrumented resolver then crashes every program at start.
#define FESCTL_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define FESCTL_VECTOR_CLONES
#endif

// G = Bd(q^-1) / A(q^-1) at q^-1 = e^{-j omega_i Ts} on an increasing grid, run by run. A
// run starts at an anchor e^{-j x_a} from std::polar and holds the next points up to
// x_a + kMaxStep (at most kBlock): about 17 anchors up to pi, more only on a grid sparser
// than kMaxStep. Every point of a run is its anchor turned by x - x_a (one Taylor rotation,
// no chain of products, so each point carries only a few ulps of rounding). Writes q^-1 to
// q_out when given (the phase needs it).
FESCTL_VECTOR_CLONES void response_at(const std::vector<double>& omegas, double Ts, std::span<const double> b,
                                      std::span<const double> a, Complex* h, Complex* q_out) {
  constexpr std::size_t kBlock = 64;
  const std::size_t n = omegas.size();
  double qr[kBlock], qi[kBlock], br[kBlock], bi[kBlock], ar[kBlock], ai[kBlock];
  std::size_t i = 0;
  while (i < n) {
    const double x_a = omegas[i] * Ts;
    const Complex anchor = std::polar(1.0, -x_a);
    const double a_re = anchor.real(), a_im = anchor.imag();
    const auto first = omegas.begin() + static_cast<std::ptrdiff_t>(i);
    const auto last = omegas.begin() + static_cast<std::ptrdiff_t>(std::min(n, i + kBlock));
    // omega <= (x_a + kMaxStep) / Ts: a step up to kMaxStep plus a rounding (the series holds).
    const std::size_t m =
        static_cast<std::size_t>(std::upper_bound(first + 1, last, (x_a + kMaxStep) / Ts) - first);
    const double* w = omegas.data() + i;
    for (std::size_t k = 0; k < m; ++k) {
      double c = 0.0, s = 0.0;
      small_rotation(w[k] * Ts - x_a, c, s);
      qr[k] = a_re * c + a_im * s;  // (a_re + j a_im)(c - j s)
      qi[k] = a_im * c - a_re * s;
    }
    horner_block(b, qr, qi, m, br, bi);
    horner_block(a, qr, qi, m, ar, ai);
    for (std::size_t k = 0; k < m; ++k) {
      // n conj(d) / |d|^2: the denominator is a polynomial on the unit circle, far from
      // overflow, so the library's scaled complex division (a call per point) is not needed.
      const double inv = 1.0 / (ar[k] * ar[k] + ai[k] * ai[k]);
      h[i + k] = Complex((br[k] * ar[k] + bi[k] * ai[k]) * inv, (bi[k] * ar[k] - br[k] * ai[k]) * inv);
    }
    if (q_out != nullptr) {
      for (std::size_t k = 0; k < m; ++k) q_out[i + k] = Complex(qr[k], qi[k]);
    }
    i += m;
  }
}

}  // namespace

std::vector<FrequencyPoint> frequency_response(const TransferFunction& G, const std::vector<double>& omegas) {
  const double nyquist = std::numbers::pi / G.Ts_s();
  check_grid(omegas, nyquist);
  // G = q^-(nk+kb) b_kb prod(1 - z_i q^-1) / prod(1 - p_i q^-1): the phase is the sum of
  // continuous factor phases, so it does not depend on how dense the grid is.
  std::vector<RootFactor> zeros, poles;
  for (const Complex& z : G.zeros()) zeros.emplace_back(z);
  for (const Complex& q : G.poles()) poles.emplace_back(q);
  const int kb = G.B().delay_order();
  const double lead = G.B()[kb];
  const double phase_base = lead < 0.0 ? std::numbers::pi : 0.0;
  const double delay = static_cast<double>(G.nk() + kb);
  // Whole turns chosen so that the phase at omega = 0 lies in (-180, 180] deg.
  double phase_at_0 = phase_base;
  for (const RootFactor& z : zeros) {
    const PhaseParts f = factor_phase_parts(z, 0.0, Complex(1.0, 0.0));
    phase_at_0 += f.offset + std::atan2(f.y, f.x);
  }
  for (const RootFactor& q : poles) {
    const PhaseParts f = factor_phase_parts(q, 0.0, Complex(1.0, 0.0));
    phase_at_0 -= f.offset + std::atan2(f.y, f.x);
  }
  const double turns = std::round(phase_at_0 / (2.0 * std::numbers::pi));
  const poly::Polynomial b_delayed = G.delayed_numerator();
  const std::span<const double> b = b_delayed.coefficient_span(), a = G.A().coefficient_span();
  const std::size_t n = omegas.size();
  std::vector<Complex> h(n), q_inv(n);
  response_at(omegas, G.Ts_s(), b, a, h.data(), q_inv.data());
  // The phase: the sum of the factors' phases, each factor's arctangents for the whole grid at
  // once (atan2_each). dB: from |H|^2 directly, one logarithm per point (log10_each).
  // Scratch left uninitialised (every element is written before it is read): zeroing it
  // would cost as much as the logarithms.
  const std::unique_ptr<double[]> scratch = std::make_unique_for_overwrite<double[]>(4 * n);
  const std::span<double> phase(scratch.get(), n), ys(scratch.get() + n, n), xs(scratch.get() + 2 * n, n),
      angles(scratch.get() + 3 * n, n);
  for (std::size_t i = 0; i < n; ++i) phase[i] = phase_base - delay * (omegas[i] * G.Ts_s());
  auto add_factor = [&](const RootFactor& f, double sign) {
    for (std::size_t i = 0; i < n; ++i) {
      const PhaseParts p = factor_phase_parts(f, omegas[i] * G.Ts_s(), std::conj(q_inv[i]));
      phase[i] += sign * p.offset;
      ys[i] = p.y;
      xs[i] = p.x;
    }
    atan2_each(ys, xs, angles);
    for (std::size_t i = 0; i < n; ++i) phase[i] += sign * angles[i];
  };
  for (const RootFactor& z : zeros) add_factor(z, 1.0);
  for (const RootFactor& q : poles) add_factor(q, -1.0);
  const std::span<double> norms = ys, logs = xs;
  for (std::size_t i = 0; i < n; ++i) norms[i] = std::norm(h[i]);
  log10_each(norms, logs);
  std::vector<FrequencyPoint> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    FrequencyPoint p;
    p.omega_rad_s = omegas[i];
    p.response = h[i];
    // |H| from |H|^2 (hypot's overflow guard is not needed: H is finite on the circle).
    p.magnitude = std::sqrt(norms[i]);
    p.magnitude_db = 10.0 * logs[i];
    p.phase_deg = (phase[i] - 2.0 * std::numbers::pi * turns) * 180.0 / std::numbers::pi;
    out.push_back(p);
  }
  return out;
}

std::vector<Complex> frequency_response_values(const TransferFunction& G, const std::vector<double>& omegas) {
  check_grid(omegas, std::numbers::pi / G.Ts_s());
  const poly::Polynomial b_delayed = G.delayed_numerator();
  const std::span<const double> b = b_delayed.coefficient_span(), a = G.A().coefficient_span();
  std::vector<Complex> h(omegas.size());
  response_at(omegas, G.Ts_s(), b, a, h.data(), nullptr);
  return h;
}

std::vector<double> log_frequency_grid(double omega_min, double omega_max, int n) {
  if (!(omega_min > 0.0) || !(omega_max > omega_min) || !std::isfinite(omega_max)) {
    throw std::invalid_argument("log_frequency_grid: need 0 < omega_min < omega_max, got " + std::to_string(omega_min) +
                                ", " + std::to_string(omega_max));
  }
  if (n < 2) throw std::invalid_argument("log_frequency_grid: n = " + std::to_string(n) + " must be >= 2");
  std::vector<double> w(static_cast<std::size_t>(n));
  const double a = std::log10(omega_min), b = std::log10(omega_max);
  for (int i = 0; i < n; ++i) w[static_cast<std::size_t>(i)] = std::pow(10.0, a + (b - a) * i / (n - 1));
  w.back() = omega_max;
  return w;
}

}  // namespace fesctl::model
