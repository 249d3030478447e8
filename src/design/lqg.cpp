#include "fesctl/design/lqg.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "fesctl/design/polynomial_tools.hpp"
#include "fesctl/poly/algebra.hpp"
#include "fesctl/poly/laurent.hpp"

namespace fesctl::design {

namespace {

std::string format(poly::Complex z) {
  std::ostringstream os;
  os.precision(6);
  os << z.real();
  if (z.imag() != 0.0) os << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "j";
  os << " (|z| = " << std::abs(z) << ")";
  return os.str();
}

double relative_residual(const poly::Polynomial& lhs, const poly::Polynomial& rhs) {
  const poly::Polynomial d = lhs - rhs;
  return max_abs_coeff(d) / std::max(max_abs_coeff(rhs), 1e-300);
}

// (C1): A R_d and B S_d must not share an unstable factor (`shared`: their common roots).
void check_c1(const poly::Polynomial& ARd, const poly::Polynomial& BSd,
              const std::vector<poly::Complex>& shared) {
  for (const poly::Complex& z : shared) {
    if (std::abs(z) >= 1.0 - 1e-9) {
      throw LqgConditionError("C1", "LQG condition (C1) fails: A R_d = " + ARd.to_string() + " and B S_d = " +
                                        BSd.to_string() + " share the unstable root z = " + format(z) +
                                        " (thesis Theorem 2.3.1)");
    }
  }
}

// (C2): unstable factors of D must be factors of R_d or of B S_d.
void check_c2(const poly::Polynomial& D, const poly::Polynomial& Rd, const poly::Polynomial& BSd) {
  std::vector<poly::Complex> pool = Rd.roots();
  const std::vector<poly::Complex> rb = BSd.roots();
  pool.insert(pool.end(), rb.begin(), rb.end());
  std::vector<bool> used(pool.size(), false);
  for (const poly::Complex& z : D.roots()) {
    if (std::abs(z) < 1.0 - 1e-9) continue;
    bool found = false;
    for (std::size_t j = 0; j < pool.size() && !found; ++j) {
      if (!used[j] && std::abs(pool[j] - z) <= 1e-6 * std::max(1.0, std::abs(z))) used[j] = found = true;
    }
    if (!found) {
      throw LqgConditionError("C2", "LQG condition (C2) fails: the unstable disturbance factor with root z = " +
                                        format(z) + " of D = " + D.to_string() +
                                        " is neither a factor of R_d = " + Rd.to_string() + " nor of B S_d = " +
                                        BSd.to_string() + " (thesis Theorem 2.3.1)");
    }
  }
}

}  // namespace

poly::Polynomial lqg_spectral_factor(const poly::Polynomial& A, const poly::Polynomial& B_delayed,
                                     const poly::Polynomial& Rd, const poly::Polynomial& Sd, double rho,
                                     double* residual) {
  if (!(rho > 0.0) || !std::isfinite(rho)) {
    throw std::invalid_argument("LQG: rho = " + std::to_string(rho) + " must be > 0");
  }
  if (B_delayed.is_zero()) {
    throw std::invalid_argument("LQG: the plant numerator B is zero (the input does not act on the output)");
  }
  if (rho > 1e8) {
    throw std::invalid_argument("LQG: rho = " + std::to_string(rho) +
                                " is above 1e8: (2.46) is then rho A R_d (A R_d)* to working precision");
  }
  // The delay cancels in B S_d S_d* B*, so B without its delay gives the same density.
  const poly::Polynomial BSd = (B_delayed * Sd).shifted(-B_delayed.delay_order());
  const poly::Polynomial ARd = A * Rd;
  poly::LaurentPolynomial phi = poly::LaurentPolynomial::para_product(BSd);
  phi += poly::LaurentPolynomial::para_product(ARd) * rho;  // (2.46)
  try {
    poly::SpectralFactor f = poly::spectral_factorize(phi);
    if (residual) *residual = f.residual;
    return cleaned(f.D);
  } catch (const poly::UnitCircleRootError& e) {
    throw LqgConditionError("C1", std::string("LQG condition (C1) fails: A R_d = ") + ARd.to_string() +
                                      " and B S_d = " + BSd.to_string() +
                                      " share a root on the unit circle, so (2.46) has no Hurwitz factor (" +
                                      e.what() + ")");
  }
}

int lqg_max_observer_degree(const poly::Polynomial& A, const poly::Polynomial& B_delayed,
                            const poly::Polynomial& Rd, const poly::Polynomial& Sd, const poly::Polynomial& Dc) {
  return (A * Rd).degree() + (B_delayed * Sd).degree() - 1 - Dc.degree();  // (2.48)
}

LqgSolution solve_lqg(const LqgProblem& p, bool force_coupled) {
  const poly::Polynomial ARd = cleaned(p.A * p.Rd);
  const poly::Polynomial Bbar = cleaned(p.B_delayed * p.Sd);  // q^-nk B S_d
  const int nk = Bbar.delay_order();
  const poly::Polynomial BSd = Bbar.shifted(-nk);

  // The common roots serve both (C1) and (C4): the root finding is most of an LQG design's cost.
  const std::vector<poly::Complex> shared = shared_roots(ARd, BSd, 1e-6);
  check_c1(ARd, BSd, shared);
  if (p.disturbance) check_c2(*p.disturbance, p.Rd, BSd);

  LqgSolution sol;
  sol.Dc = lqg_spectral_factor(p.A, p.B_delayed, p.Rd, p.Sd, p.rho, &sol.spectral_residual);
  sol.max_degree_C = lqg_max_observer_degree(p.A, p.B_delayed, p.Rd, p.Sd, sol.Dc);
  const poly::Polynomial C = cleaned(p.C);
  if (C.degree() > sol.max_degree_C) {
    throw LqgConditionError("2.48", "LQG: deg C = " + std::to_string(C.degree()) + " exceeds the bound (2.48) deg C <= " +
                                        std::to_string(sol.max_degree_C) +
                                        " = deg(A R_d) + deg(q^-nk B S_d) - 1 - deg D_c; choose a lower observer_order");
  }
  if (C[0] == 0.0) {
    throw LqgConditionError("C3", "LQG condition (C3) fails: C = " + C.to_string() + " has c_0 = 0, C/A is not proper");
  }
  sol.A_cl = sol.Dc * C;  // (2.47)

  // (C4): coprime A R_d and B S_d -> the implied equation alone (Theorem 2.3.2).
  const bool c4 = shared.empty();
  if (c4 && !force_coupled) {
    const poly::DiophantineSolution d = poly::solve_diophantine(ARd, Bbar, sol.A_cl);
    sol.R_bar = d.R;
    sol.S_bar = d.S;
    sol.coupled = false;
  } else {
    // Theorem 2.3.1: (2.44) in S̄, X with deg X = g - 1.
    const int nd = sol.Dc.degree();
    const int nbs = BSd.degree();
    const int g = std::max({nd, nk + nbs, ARd.degree()});
    const poly::Polynomial Dt = sol.Dc.reciprocal().shifted(g - nd);      // q^-g D_c(q)
    const poly::Polynomial rhs1 = BSd.reciprocal().shifted(g - nk - nbs) * C;  // q^-g q^nk B(q) S_d(q) C
    const poly::DiophantineSolution d = poly::solve_diophantine(Dt, ARd, rhs1);
    sol.S_bar = cleaned(d.R);
    const poly::Polynomial X = d.S;
    // R̄ from the implied equation (2.47) by exact division by A R_d ...
    sol.R_bar = cleaned(exact_divide(sol.A_cl - Bbar * sol.S_bar, ARd, "LQG (2.47)", 1e-6));
    // ... and (2.45) must hold with the same X.
    const poly::Polynomial lhs45 = Dt * sol.R_bar - X * Bbar;
    const poly::Polynomial rhs45 = ARd.reciprocal().shifted(g - ARd.degree()) * C * p.rho;
    const double r45 = relative_residual(lhs45, rhs45);
    if (r45 > 1e-6) {
      throw std::runtime_error("LQG: the coupled equations (2.44)-(2.45) are inconsistent (residual of (2.45) = " +
                               std::to_string(r45) + ")");
    }
    sol.coupled = true;
  }
  sol.residual = relative_residual(ARd * sol.R_bar + Bbar * sol.S_bar, sol.A_cl);
  if (!(sol.residual <= kLqgRelativeTolerance)) {
    throw poly::NumericalAccuracyError("LQG: residual of (2.47) max|A R_d R̄ + q^-nk B S_d S̄ - D_c C| / max|A_cl| = " +
                                       std::to_string(sol.residual) + " exceeds the tolerance " +
                                       std::to_string(kLqgRelativeTolerance));
  }
  return sol;
}

}  // namespace fesctl::design
