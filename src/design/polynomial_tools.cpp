#include "fesctl/design/polynomial_tools.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fesctl::design {

double max_abs_coeff(const poly::Polynomial& p) {
  double m = 0.0;
  for (double v : p.coeffs()) m = std::max(m, std::abs(v));
  return m;
}

poly::Polynomial exact_divide(const poly::Polynomial& a, const poly::Polynomial& b, const char* what,
                              double relative_tol) {
  const poly::DivisionResult d = poly::divide(a, b);
  const double scale = std::max(max_abs_coeff(a), 1e-300);
  const double rem = max_abs_coeff(d.remainder) / scale;
  if (rem > relative_tol) {
    throw std::invalid_argument(std::string(what) + ": " + b.to_string() + " does not divide " + a.to_string() +
                                " (relative remainder " + std::to_string(rem) + ")");
  }
  return d.quotient;
}

std::vector<poly::Complex> shared_roots(const poly::Polynomial& a, const poly::Polynomial& b, double tol) {
  std::vector<poly::Complex> ra = a.roots();
  std::vector<poly::Complex> rb = b.roots();
  std::vector<bool> used(rb.size(), false);
  std::vector<poly::Complex> out;
  for (const poly::Complex& z : ra) {
    for (std::size_t j = 0; j < rb.size(); ++j) {
      if (!used[j] && std::abs(z - rb[j]) <= tol * std::max(1.0, std::abs(z))) {
        used[j] = true;
        out.push_back(z);
        break;
      }
    }
  }
  return out;
}

bool all_inside_unit_circle(const std::vector<poly::Complex>& roots) {
  return std::all_of(roots.begin(), roots.end(), [](const poly::Complex& z) { return std::abs(z) < 1.0; });
}

double spectral_radius(const std::vector<poly::Complex>& roots) {
  double m = 0.0;
  for (const poly::Complex& z : roots) m = std::max(m, std::abs(z));
  return m;
}

poly::Polynomial cleaned(const poly::Polynomial& p, double relative_tol) { return p.trimmed(relative_tol); }

}  // namespace fesctl::design
