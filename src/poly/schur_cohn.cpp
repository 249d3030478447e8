#include "fesctl/poly/schur_cohn.hpp"

#include <array>
#include <cmath>

namespace fesctl::poly {

int roots_outside(std::span<const double> p, double radius) {
  std::size_t first = 0, last = p.size();
  while (first < last && p[first] == 0.0) ++first;
  while (last > first && p[last - 1] == 0.0) --last;
  if (last <= first) return -1;
  const int n = static_cast<int>(last - first) - 1;
  if (n > kSchurCohnMaxDegree) return -1;
  std::array<double, kSchurCohnMaxDegree + 1> alpha{};
  std::array<double, kSchurCohnMaxDegree + 1> k{};
  double scale = 1.0 / p[first];
  for (int i = 0; i <= n; ++i) {
    alpha[i] = p[first + i] * scale;
    scale /= radius;
  }
  for (int m = n; m >= 1; --m) {
    const double km = alpha[m];
    k[m] = km;
    const double den = 1.0 - km * km;
    if (!(std::abs(den) > 1e-13)) return -1;
    for (int j = 0, l = m; j <= l; ++j, --l) {
      const double aj = alpha[j], al = alpha[l];
      alpha[j] = (aj - km * al) / den;
      alpha[l] = (al - km * aj) / den;
    }
  }
  int inside = 0;
  for (int m = 1; m <= n; ++m) inside = std::abs(k[m]) < 1.0 ? inside + 1 : (m - 1) - inside;
  return n - inside;
}

}  // namespace fesctl::poly
