#include "fesctl/poly/algebra.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "fesctl/poly/roots.hpp"
#include "fesctl/poly/schur_cohn.hpp"

namespace fesctl::poly {

namespace {

std::string format_complex(Complex z) {
  std::ostringstream os;
  os.precision(12);
  if (std::isinf(z.real())) return "z = infinity (a common delay factor q^-1)";
  os << "z = " << z.real();
  if (z.imag() != 0.0) os << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "j";
  os << " (|z| = " << std::abs(z) << ")";
  return os.str();
}

void require_nonzero(const Polynomial& p, const char* what, const char* name) {
  if (p.is_zero()) throw std::invalid_argument(std::string(what) + ": " + name + " is the zero polynomial");
}

// (A R + B S - A_cl) coefficient-wise in long double, max abs value.
double diophantine_residual(const Polynomial& A, const Polynomial& B, const Polynomial& A_cl,
                            const Polynomial& R, const Polynomial& S) {
  const int n = std::max({A.size() + R.size() - 1, B.size() + S.size() - 1, A_cl.size()});
  // Low degrees (the usual case) sum on the stack.
  std::array<long double, 64> small{};
  std::vector<long double> large;
  if (n > static_cast<int>(small.size())) large.assign(static_cast<std::size_t>(n), 0.0L);
  long double* e = n > static_cast<int>(small.size()) ? large.data() : small.data();
  for (int i = 0; i < A.size(); ++i)
    for (int j = 0; j < R.size(); ++j) e[static_cast<std::size_t>(i + j)] += static_cast<long double>(A[i]) * R[j];
  for (int i = 0; i < B.size(); ++i)
    for (int j = 0; j < S.size(); ++j) e[static_cast<std::size_t>(i + j)] += static_cast<long double>(B[i]) * S[j];
  for (int i = 0; i < A_cl.size(); ++i) e[static_cast<std::size_t>(i)] -= A_cl[i];
  long double m = 0.0L;
  for (int i = 0; i < n; ++i) m = std::max(m, std::fabs(e[i]));
  return static_cast<double>(m);
}

// Closest pair (a root of a, a root of b); distance measured relative to max(1, |z|).
std::optional<std::pair<Complex, double>> closest_roots(const Polynomial& a, const Polynomial& b) {
  if (a.delay_order() > 0 && b.delay_order() > 0) {
    return std::make_pair(Complex(std::numeric_limits<double>::infinity(), 0.0), 0.0);
  }
  const std::vector<Complex> ra = a.roots();
  const std::vector<Complex> rb = b.roots();
  std::optional<std::pair<Complex, double>> best;
  for (const Complex& x : ra) {
    for (const Complex& y : rb) {
      const double d = std::abs(x - y) / std::max(1.0, std::abs(x));
      if (!best || d < best->second) best = std::make_pair(0.5 * (x + y), d);
    }
  }
  return best;
}

// Hager/Higham estimate of ||M^-1||_1 from a pivoted QR of M (M P = Q R): a few solves with
// M and M^T, O(n^2) each, written as plain loops over the QR's factors: at the sizes of a
// design (n <= 16) Eigen's general solve and Householder-sequence products cost several times
// the arithmetic. Q = H_0 H_1 ... H_(n-1), H_k = I - tau_k v_k v_k^T with v_k(k) = 1 and v_k(i)
// = matrixQR()(i, k) below the diagonal. Vec: the vector type matching the QR's matrix (fixed
// capacity for small systems, so that the estimate allocates nothing there). Only the estimate
// takes these loops; the solution itself is Eigen's qr.solve().
template <typename Vec, typename QR>
double inverse_norm1_estimate(const QR& qr) {
  const auto& m = qr.matrixQR();
  const auto& tau = qr.hCoeffs();
  const auto& perm = qr.colsPermutation().indices();
  const Eigen::Index n = m.rows();
  auto reflect = [&](Vec& x, Eigen::Index k) {  // x <- H_k x
    double s = x(k);
    for (Eigen::Index i = k + 1; i < n; ++i) s += m(i, k) * x(i);
    s *= tau(k);
    x(k) -= s;
    for (Eigen::Index i = k + 1; i < n; ++i) x(i) -= s * m(i, k);
  };
  auto solve = [&](const Vec& b) {  // M^-1 b = P R^-1 Q^T b
    Vec w = b;
    for (Eigen::Index k = 0; k < n; ++k) reflect(w, k);  // Q^T = H_(n-1) ... H_0
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      double v = w(i);
      for (Eigen::Index j = i + 1; j < n; ++j) v -= m(i, j) * w(j);
      w(i) = v / m(i, i);
    }
    Vec y(n);
    for (Eigen::Index j = 0; j < n; ++j) y(perm(j)) = w(j);
    return y;
  };
  auto solve_transposed = [&](const Vec& b) {  // M^-T b = Q R^-T P^T b
    Vec w(n);
    for (Eigen::Index j = 0; j < n; ++j) w(j) = b(perm(j));
    for (Eigen::Index i = 0; i < n; ++i) {
      double v = w(i);
      for (Eigen::Index j = 0; j < i; ++j) v -= m(j, i) * w(j);
      w(i) = v / m(i, i);
    }
    for (Eigen::Index k = n - 1; k >= 0; --k) reflect(w, k);
    return w;
  };
  Vec x = Vec::Constant(n, 1.0 / static_cast<double>(n));
  double estimate = 0.0;
  for (int iteration = 0; iteration < 5; ++iteration) {
    const Vec y = solve(x);
    const double norm_y = y.template lpNorm<1>();
    if (iteration > 0 && norm_y <= estimate) break;
    estimate = norm_y;
    Vec xi(n);
    for (Eigen::Index i = 0; i < n; ++i) xi(i) = y(i) >= 0.0 ? 1.0 : -1.0;
    const Vec z = solve_transposed(xi);
    Eigen::Index j = 0;
    const double zmax = z.cwiseAbs().maxCoeff(&j);
    if (zmax <= z.dot(x)) break;
    x.setZero();
    x(j) = 1.0;
  }
  return estimate;
}

}  // namespace

bool strictly_stable(const Polynomial& p) {
  const int n = p.degree();
  if (n < 0) throw std::invalid_argument("strictly_stable: p is the zero polynomial");
  if (p[0] == 0.0) {
    throw std::invalid_argument("strictly_stable: p_0 = 0 in " + p.to_string() +
                                " (a delay factor; its roots are not in the z-plane)");
  }
  if (n > kSchurCohnMaxDegree) {  // beyond the recursion's stack workspace: the roots
    const std::vector<Complex> r = p.roots();
    return std::all_of(r.begin(), r.end(), [](Complex z) { return std::abs(z) < 1.0; });
  }
  return roots_outside(p.coefficient_span(), 1.0) == 0;  // -1 (a root on the circle) is not stable
}

double damping_ratio(Complex z) {
  const double r = std::abs(z);
  if (r == 0.0) return 1.0;
  const double lr = std::log(r);
  const double th = std::arg(z);
  const double den = std::hypot(lr, th);
  if (den == 0.0) return 0.0;  // z = 1: a pure integrator, no damping
  return -lr / den;
}

namespace {
Factorization split(const Polynomial& p, const char* what, bool (*keep)(Complex, double, double), double x,
                    double y) {
  require_nonzero(p, what, "p");
  const int k = p.delay_order();
  const double gain = p[k];
  std::vector<Complex> in, out;
  for (const Complex& z : p.roots()) (keep(z, x, y) ? in : out).push_back(z);
  return {Polynomial::from_roots(in), Polynomial::from_roots(out, gain).shifted(k)};
}
}  // namespace

Factorization factor_well_damped(const Polynomial& p, double max_radius, double min_damping) {
  if (!(max_radius > 0.0) || !std::isfinite(max_radius)) {
    throw std::invalid_argument("factor_well_damped: max_radius = " + std::to_string(max_radius) +
                                " must be positive and finite");
  }
  if (!(min_damping >= -1.0 && min_damping <= 1.0)) {
    throw std::invalid_argument("factor_well_damped: min_damping = " + std::to_string(min_damping) +
                                " must lie in [-1, 1]");
  }
  return split(
      p, "factor_well_damped",
      [](Complex z, double r, double zeta) { return std::abs(z) < r && damping_ratio(z) >= zeta; },
      max_radius, min_damping);
}

Factorization factor_stable(const Polynomial& p, double margin) {
  if (!(margin >= 0.0 && margin < 1.0)) {
    throw std::invalid_argument("factor_stable: margin = " + std::to_string(margin) + " must lie in [0, 1)");
  }
  return split(
      p, "factor_stable", [](Complex z, double m, double) { return std::abs(z) < 1.0 - m; }, margin, 0.0);
}

std::optional<Complex> common_root(const Polynomial& a, const Polynomial& b, double tol) {
  require_nonzero(a, "common_root", "a");
  require_nonzero(b, "common_root", "b");
  if (!(tol >= 0.0)) throw std::invalid_argument("common_root: tol = " + std::to_string(tol) + " < 0");
  const auto best = closest_roots(a, b);
  if (best && best->second <= tol) return best->first;
  return std::nullopt;
}

bool coprime(const Polynomial& a, const Polynomial& b, double tol) { return !common_root(a, b, tol); }

NotCoprimeError::NotCoprimeError(Complex shared_root, const std::string& message)
    : std::invalid_argument(message), root_(shared_root) {}

UnitCircleRootError::UnitCircleRootError(Complex root, const std::string& message)
    : std::invalid_argument(message), root_(root) {}

constexpr double kRootCheckCondition = 1e5;

namespace {
// p when its last coefficient is non-zero (p.trimmed() would equal p), else p.trimmed() in storage.
const Polynomial& without_trailing_zeros(const Polynomial& p, Polynomial& storage) {
  if (p.size() == 1 || p[p.size() - 1] != 0.0) return p;
  storage = p.trimmed();
  return storage;
}
}  // namespace
constexpr int kSmallSylvester = 16;  // systems up to this size live on the stack

// The QR solve of the Sylvester system (2.32) into sol.R, sol.S and sol.condition_estimate.
// Mat/Vec are dynamic Eigen types, with a fixed capacity for small systems (no allocation).
// (An LU with partial pivoting was tried: 0.6-1.8 µs faster per design, but its answers differ
// from the QR's at the rounding level, and the sessions' closed loops carry such differences
// into their summaries; the rank-revealing QR also decides coprimeness.)
template <typename Mat, typename Vec>
void solve_sylvester(const Polynomial& A, const Polynomial& B, const Polynomial& C, int nr, int ns,
                     double normA, double normB, DiophantineSolution& sol) {
  const int na = A.degree(), nb = B.degree(), n = nr + ns;
  // The scaled columns once (the same quotients as per entry).
  Coefficients a_scaled(A.coeffs()), b_scaled(B.coeffs());
  for (double& v : a_scaled) v /= normA;
  for (double& v : b_scaled) v /= normB;
  Mat M = Mat::Zero(n, n);
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i <= na && i + j < n; ++i) M(i + j, j) = a_scaled[static_cast<std::size_t>(i)];
  for (int j = 0; j < ns; ++j)
    for (int i = 0; i <= nb && i + j < n; ++i) M(i + j, nr + j) = b_scaled[static_cast<std::size_t>(i)];
  Vec rhs(n);
  const std::span<const double> c = C.coefficient_span();
  for (int i = 0; i < n; ++i) rhs(i) = i < static_cast<int>(c.size()) ? c[static_cast<std::size_t>(i)] : 0.0;

  auto unpack = [&](const Vec& v) {
    Coefficients r(static_cast<std::size_t>(std::max(nr, 1)), 0.0),
        s(static_cast<std::size_t>(std::max(ns, 1)), 0.0);
    for (int j = 0; j < nr; ++j) r[static_cast<std::size_t>(j)] = v(j) / normA;
    for (int j = 0; j < ns; ++j) s[static_cast<std::size_t>(j)] = v(nr + j) / normB;
    sol.R = Polynomial(std::move(r));
    sol.S = Polynomial(std::move(s));
  };
  const Eigen::ColPivHouseholderQR<Mat> qr(M);
  const bool singular = qr.rank() < n;
  // 1-norm condition estimate of the column-scaled Sylvester matrix.
  double norm1 = 0.0;
  for (int j = 0; j < n; ++j) norm1 = std::max(norm1, M.col(j).template lpNorm<1>());
  sol.condition_estimate =
      singular ? std::numeric_limits<double>::infinity() : norm1 * inverse_norm1_estimate<Vec>(qr);
  if (singular || !(sol.condition_estimate < 1e15)) {
    const auto near = closest_roots(A, B);
    const Complex z = near ? near->first : Complex(std::numeric_limits<double>::quiet_NaN(), 0.0);
    throw NotCoprimeError(z, "solve_diophantine: the Sylvester matrix of A = " + A.to_string() +
                                 " and B = " + B.to_string() + " is singular (condition estimate " +
                                 std::to_string(sol.condition_estimate) + "); nearest shared root " +
                                 format_complex(z) + "; A and B are not coprime (thesis Theorem 2.3.2 (C4))");
  }
  // Roots closer than 1e-6 make the Sylvester matrix nearly singular; only then is it worth
  // computing the roots (the costly part at low degree) to apply the coprimeness tolerance.
  if (sol.condition_estimate > kRootCheckCondition) {
    if (auto shared = common_root(A, B, 1e-6)) {
      throw NotCoprimeError(*shared, "solve_diophantine: A = " + A.to_string() + " and B = " + B.to_string() +
                                         " share the root " + format_complex(*shared) +
                                         "; they are not coprime (thesis Theorem 2.3.2 (C4))");
    }
  }
  unpack(Vec(qr.solve(rhs)));
}

DiophantineSolution solve_diophantine(const Polynomial& A_in, const Polynomial& B_in, const Polynomial& A_cl_in) {
  require_nonzero(A_in, "solve_diophantine", "A");
  require_nonzero(B_in, "solve_diophantine", "B");
  // Trailing zeros trimmed; the inputs themselves when they have none (no copies).
  Polynomial A_trimmed, B_trimmed, C_trimmed;
  const Polynomial& A = without_trailing_zeros(A_in, A_trimmed);
  const Polynomial& B = without_trailing_zeros(B_in, B_trimmed);
  const Polynomial& C = without_trailing_zeros(A_cl_in, C_trimmed);
  const int na = A.degree();
  const int nb = B.degree();
  const int nc = std::max(C.degree(), 0);

  // Degrees of the minimal solution, thesis (2.34)-(2.41).
  int deg_R, deg_S;
  if (nc <= na + nb - 1) {  // (2.39)
    deg_R = nb - 1;         // (2.40)
    deg_S = na - 1;         // (2.41)
  } else {
    deg_S = na - 1;       // (2.34)
    deg_R = nc - na;      // (2.36) with deg A_cl > deg A + deg B - 1
  }
  const int nr = deg_R + 1, ns = deg_S + 1, n = nr + ns;  // (2.33)

  // Sylvester system (2.32), columns scaled to unit 2-norm (A columns by 1/|A|, B columns
  // by 1/|B|) so that the pivoted QR sees comparable columns.
  double normA = 0.0, normB = 0.0;
  for (double v : A.coeffs()) normA += v * v;
  for (double v : B.coeffs()) normB += v * v;
  normA = std::sqrt(normA);
  normB = std::sqrt(normB);
  DiophantineSolution sol;
  if (n == 0) {
    sol.R = Polynomial();
    sol.S = Polynomial();
    sol.residual = diophantine_residual(A, B, C, sol.R, sol.S);
    return sol;
  }
  if (n <= kSmallSylvester) {
    using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kSmallSylvester, kSmallSylvester>;
    using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kSmallSylvester, 1>;
    solve_sylvester<Mat, Vec>(A, B, C, nr, ns, normA, normB, sol);
  } else {
    solve_sylvester<Eigen::MatrixXd, Eigen::VectorXd>(A, B, C, nr, ns, normA, normB, sol);
  }
  sol.residual = diophantine_residual(A, B, C, sol.R, sol.S);

  // No iterative refinement: the column-pivoting QR is backward stable, so the residual is
  // already a few eps times max|A_cl| + max|A| max|R| + max|B| max|S| at any condition
  // (test ResidualAtRoundingLevelWellAndIllConditioned prints the worst case; a refinement
  // step in long double did not lower it and no test could tell it was there).
  auto max_abs = [](const Polynomial& p) {
    double m = 0.0;
    for (double v : p.coeffs()) m = std::max(m, std::abs(v));
    return m;
  };
  sol.residual_tolerance = kDiophantineRelativeTolerance *
                           (max_abs(C) + max_abs(A) * max_abs(sol.R) + max_abs(B) * max_abs(sol.S));
  if (!(sol.residual <= sol.residual_tolerance)) {
    std::ostringstream os;
    os << "solve_diophantine: residual max|A R + B S - A_cl| = " << sol.residual << " exceeds the tolerance "
       << sol.residual_tolerance << " (condition estimate " << sol.condition_estimate << ") for A = " << A.to_string()
       << ", B = " << B.to_string();
    throw NumericalAccuracyError(os.str());
  }
  return sol;
}

namespace {

double spectral_residual(const Polynomial& D, const LaurentPolynomial& phi, int n) {
  const LaurentPolynomial dd = LaurentPolynomial::para_product(D);
  double m = 0.0, e = 0.0;
  for (int k = -n; k <= n; ++k) {
    m = std::max(m, std::abs(phi[k]));
    e = std::max(e, std::abs(dd[k] - phi[k]));
  }
  return m > 0.0 ? e / m : e;
}

// Up to this half-degree the roots of q^-n phi are found through x = z + 1/z (a degree-n
// instead of a degree-2n eigenproblem); the Chebyshev-like basis change loses about
// n log10(2) digits, which the Newton refinement below recovers. Beyond it the
// degree-2n companion matrix is used directly.
constexpr int kPalindromicMaxDegree = 12;

// phi(z) = l_0 + sum_k l_k (z^k + z^-k) = P(x) with c_k(x) = z^k + z^-k, c_1 = x,
// c_{k+1} = x c_k - c_{k-1} (c_0 = 2). Each root x gives the pair z, 1/z of
// z^2 - x z + 1 = 0.
std::vector<Complex> symmetric_roots_via_x(const std::vector<double>& l) {
  const int n = static_cast<int>(l.size()) - 1;
  std::vector<double> P(static_cast<std::size_t>(n) + 1, 0.0);  // ascending powers of x
  std::vector<double> prev(static_cast<std::size_t>(n) + 1, 0.0), cur(static_cast<std::size_t>(n) + 1, 0.0),
      next(static_cast<std::size_t>(n) + 1, 0.0);
  prev[0] = 2.0;  // c_0
  cur[1] = 1.0;   // c_1
  P[0] = l[0];
  for (int k = 1; k <= n; ++k) {
    for (int i = 0; i <= k; ++i) P[static_cast<std::size_t>(i)] += l[static_cast<std::size_t>(k)] * cur[static_cast<std::size_t>(i)];
    if (k == n) break;
    for (int i = 0; i <= k + 1; ++i) {
      next[static_cast<std::size_t>(i)] = (i > 0 ? cur[static_cast<std::size_t>(i - 1)] : 0.0) - prev[static_cast<std::size_t>(i)];
    }
    std::swap(prev, cur);
    std::swap(cur, next);
  }
  std::vector<double> desc(P.rbegin(), P.rend());
  const std::vector<Complex> xs = polynomial_roots_descending(desc);
  std::vector<Complex> z;
  z.reserve(2 * xs.size());
  for (const Complex& x : xs) {
    const Complex s = std::sqrt(x * x - 4.0);
    const Complex big = std::real(std::conj(x) * s) >= 0.0 ? 0.5 * (x + s) : 0.5 * (x - s);
    z.push_back(big);
    z.push_back(1.0 / big);
  }
  return z;
}

}  // namespace

SpectralFactor spectral_factorize(const LaurentPolynomial& phi_in) {
  if (!phi_in.is_symmetric(1e-10)) {
    const int extent = std::max(std::abs(phi_in.lowest_power()), std::abs(phi_in.highest_power()));
    std::ostringstream os;
    os.precision(12);
    os << "spectral_factorize: phi is not symmetric";
    for (int k = 1; k <= extent; ++k) {
      if (phi_in[k] != phi_in[-k]) {
        os << " (coefficient of q^-" << k << " = " << phi_in[k] << ", of q^" << k << " = " << phi_in[-k] << ")";
        break;
      }
    }
    throw std::invalid_argument(os.str());
  }
  // Symmetrise and find the extent n: phi = sum_{k=-n}^{n} l_k q^-k, l_n != 0.
  int n = std::max(std::abs(phi_in.lowest_power()), std::abs(phi_in.highest_power()));
  std::vector<double> l(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) l[static_cast<std::size_t>(k)] = 0.5 * (phi_in[k] + phi_in[-k]);
  while (n > 0 && l[static_cast<std::size_t>(n)] == 0.0) --n;
  l.resize(static_cast<std::size_t>(n) + 1);
  std::vector<double> full(static_cast<std::size_t>(2 * n + 1));
  for (int i = 0; i <= 2 * n; ++i)
    full[static_cast<std::size_t>(i)] = l[static_cast<std::size_t>(std::abs(i - n))];
  const LaurentPolynomial phi(-n, full);

  SpectralFactor out;
  if (n == 0) {
    if (!(l[0] > 0.0)) {
      throw std::invalid_argument("spectral_factorize: phi = " + std::to_string(l[0]) + " is not positive");
    }
    out.D = Polynomial::constant(std::sqrt(l[0]));
    out.residual = spectral_residual(out.D, phi, 0);
    return out;
  }

  // Roots of q^-n phi come in pairs z, 1/z (thesis (2.46)); D takes those inside |z| < 1.
  const std::vector<Complex> r = n <= kPalindromicMaxDegree ? symmetric_roots_via_x(l) : Polynomial(full).roots();
  // A root on |z| = 1 is (at least) double, so its computed copies split off the circle by
  // about sqrt(eps). Only phi itself can tell such a root from a genuine pair z, 1/z close to
  // the circle: on the circle phi = |D|^2, which vanishes to rounding level at a circle
  // root and is |D(e^{j arg z})|^2 > 0 otherwise.
  // Evaluated in double, phi on the circle carries an absolute rounding error of about
  // eps sum |l_k|; a value within 64 times that is zero as far as the data can tell.
  double phi_scale = 0.0;
  for (double v : full) phi_scale += std::abs(v);
  const double rounding_level = 64.0 * std::numeric_limits<double>::epsilon() * phi_scale;
  for (const Complex& z : r) {
    if (std::abs(std::abs(z) - 1.0) > 1e-4) continue;
    const double on_circle = std::abs(phi.at_frequency(std::arg(z), 1.0));
    if (on_circle <= rounding_level) {
      std::ostringstream os;
      os.precision(3);
      os << "spectral_factorize: phi has a root on the unit circle at " << format_complex(z) << " (|phi| there is "
         << on_circle << ", at the rounding level " << rounding_level
         << "); no stable spectral factor exists (thesis condition (C2))";
      throw UnitCircleRootError(z, os.str());
    }
  }
  // The roots come in pairs z, 1/z: the n of smallest modulus are the inside ones. A pair
  // close to the circle may be computed with both members on one side; such a root is
  // reflected into the disc (1/conj z) and the Newton refinement below restores accuracy.
  std::vector<Complex> sorted(r);
  std::sort(sorted.begin(), sorted.end(), [](const Complex& a, const Complex& b) { return std::abs(a) < std::abs(b); });
  std::vector<Complex> inside(sorted.begin(), sorted.begin() + n);
  for (Complex& z : inside) {
    if (std::abs(z) >= 1.0) z = 1.0 / std::conj(z);
  }
  const Polynomial D0 = Polynomial::from_roots(inside);
  // Gain by least squares over the coefficients: phi ~ g^2 D0 D0*.
  const LaurentPolynomial p0 = LaurentPolynomial::para_product(D0);
  double num = 0.0, den = 0.0;
  for (int k = -n; k <= n; ++k) {
    num += p0[k] * phi[k];
    den += p0[k] * p0[k];
  }
  const double g2 = num / den;
  if (!(g2 > 0.0)) {
    throw std::invalid_argument("spectral_factorize: phi is negative on the unit circle (phi(1) = " +
                                std::to_string(phi.at_frequency(0.0, 1.0).real()) + ")");
  }
  Polynomial D = D0 * std::sqrt(g2);
  double res = spectral_residual(D, phi, n);

  // Newton (Wilson) refinement: D + Delta with D Delta* + Delta D* = phi - D D*, coefficients
  // k = 0..n. Quadratically convergent while D is stable; the Jacobian is nonsingular for a
  // stable D (no root pair z_i z_j = 1) but its condition grows as roots approach |z| = 1,
  // so we keep the best iterate and stop after two steps without progress.
  Polynomial current = D;
  int stalls = 0;
  for (int it = 0; it < 8 && res > 1e-15 && stalls < 2; ++it) {
    const LaurentPolynomial dd = LaurentPolynomial::para_product(current);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
    Eigen::VectorXd e(n + 1);
    for (int k = 0; k <= n; ++k) {
      e(k) = phi[k] - dd[k];
      for (int j = 0; j <= n; ++j) {
        double v = 0.0;
        if (j >= k) v += current[j - k];
        if (j + k <= n) v += current[j + k];
        M(k, j) = v;
      }
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
    Eigen::VectorXd delta = qr.solve(e);
    // Two steps of iterative refinement (residual of the linear system in long double):
    // the Jacobian's condition grows as roots approach the circle or cluster.
    for (int refine = 0; refine < 2; ++refine) {
      Eigen::VectorXd lin_res(n + 1);
      for (int k = 0; k <= n; ++k) {
        long double acc = e(k);
        for (int j = 0; j <= n; ++j) acc -= static_cast<long double>(M(k, j)) * delta(j);
        lin_res(k) = static_cast<double>(acc);
      }
      delta += qr.solve(lin_res);
    }
    // Full step first; when it does not reduce the residual (the quadratic term Delta Delta*
    // dominates for ill-conditioned factors) try shorter steps.
    bool improved = false;
    std::optional<Polynomial> full_step;
    for (double t = 1.0; t >= 0.125 && !improved; t *= 0.5) {
      Coefficients c = current.coeffs();
      c.resize(static_cast<std::size_t>(n) + 1, 0.0);
      bool finite = true;
      for (int j = 0; j <= n; ++j) {
        c[static_cast<std::size_t>(j)] += t * delta(j);
        finite = finite && std::isfinite(c[static_cast<std::size_t>(j)]);
      }
      if (!finite) break;
      Polynomial trial(std::move(c));
      const double trial_res = spectral_residual(trial, phi, n);
      if (trial_res < res) {
        D = trial;
        res = trial_res;
        current = std::move(trial);
        improved = true;
      } else if (t == 1.0) {
        full_step = std::move(trial);
      }
    }
    // Without progress, continue from the full Newton step (it may pass a worse point).
    if (!improved && full_step) current = std::move(*full_step);
    stalls = improved ? 0 : stalls + 1;
  }
  if (D[0] < 0.0) D *= -1.0;
  // The promise is a Hurwitz factor: check it after refinement, and check the residual.
  out.max_root_radius = 0.0;
  for (const Complex& z : D.roots()) out.max_root_radius = std::max(out.max_root_radius, std::abs(z));
  if (!(out.max_root_radius < 1.0)) {
    std::ostringstream os;
    os.precision(12);
    os << "spectral_factorize: the refined factor D = " << D.to_string() << " has a root at |z| = " << out.max_root_radius
       << ", not strictly inside the unit circle: phi's roots lie too close to |z| = 1 to be separated in double "
          "precision";
    throw NumericalAccuracyError(os.str());
  }
  if (!(res <= kSpectralRelativeTolerance)) {
    std::ostringstream os;
    os << "spectral_factorize: relative residual max|D D* - phi| / max|phi| = " << res << " exceeds the tolerance "
       << kSpectralRelativeTolerance << " (D = " << D.to_string() << ")";
    throw NumericalAccuracyError(os.str());
  }
  out.D = std::move(D);
  out.residual = res;
  return out;
}

}  // namespace fesctl::poly
