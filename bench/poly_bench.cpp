// Polynomial core: multiplication, roots, Diophantine (2.30)-(2.41) and spectral
// factorisation (2.46) at the degrees of the cycling designs (5) and of plug-in
// repetitive control (N = 75, degree ~80).
#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <vector>

#include "fesctl/poly/algebra.hpp"
#include "fesctl/poly/laurent.hpp"
#include "fesctl/poly/polynomial.hpp"

namespace {

using fesctl::poly::Complex;
using fesctl::poly::LaurentPolynomial;
using fesctl::poly::Polynomial;

Polynomial random_stable(int n, unsigned seed, double max_radius = 0.9) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> rad(0.1, max_radius), ang(0.0, std::numbers::pi);
  std::vector<Complex> r;
  while (static_cast<int>(r.size()) + 2 <= n) {
    const Complex z = std::polar(rad(gen), ang(gen));
    r.push_back(z);
    r.push_back(std::conj(z));
  }
  if (static_cast<int>(r.size()) < n) r.emplace_back(rad(gen), 0.0);
  return Polynomial::from_roots(r);
}

Polynomial repetitive(int N) {
  std::vector<double> c(static_cast<std::size_t>(N) + 1, 0.0);
  c.front() = 1.0;
  c.back() = -1.0;
  return Polynomial(c);
}

void BM_Multiply(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Polynomial a = random_stable(n, 1), b = random_stable(n, 2);
  for (auto _ : state) benchmark::DoNotOptimize(a * b);
}
BENCHMARK(BM_Multiply)->Arg(5)->Arg(80);

void BM_Roots(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Polynomial a = random_stable(n, 3);
  for (auto _ : state) benchmark::DoNotOptimize(a.roots());
}
BENCHMARK(BM_Roots)->Arg(5)->Arg(80);

// Degree 5: M1 with integral action and noise filter, A = (1 - q^-1)(1 - 0.985 q^-1),
// B = 0.0035 q^-3 (1 + q^-1), deg A_cl = 5 (2.39).
void BM_DiophantineDegree5(benchmark::State& state) {
  const Polynomial A = Polynomial{1.0, -1.0} * Polynomial{1.0, -0.985};
  const Polynomial B = Polynomial{0.0, 0.0, 0.0, 0.0035} * Polynomial{1.0, 1.0};
  const Polynomial Acl = random_stable(5, 4, 0.8);
  for (auto _ : state) benchmark::DoNotOptimize(fesctl::poly::solve_diophantine(A, B, Acl));
}
BENCHMARK(BM_DiophantineDegree5);

// Degree 80: repetitive control, A = (1 - q^-75)(1 - 0.968 q^-1)(1 - q^-1), B = 0.0039 q^-3
// (1 + q^-1), deg A_cl = 81: an 81 x 81 Sylvester system.
void BM_DiophantineDegree80(benchmark::State& state) {
  const Polynomial A = repetitive(75) * Polynomial{1.0, -0.968} * Polynomial{1.0, -1.0};
  const Polynomial B = Polynomial{0.0, 0.0, 0.0, 0.0039} * Polynomial{1.0, 1.0};
  const Polynomial Acl = random_stable(A.degree() + B.degree() - 1, 5, 0.8);
  for (auto _ : state) benchmark::DoNotOptimize(fesctl::poly::solve_diophantine(A, B, Acl));
}
BENCHMARK(BM_DiophantineDegree80);

void BM_SpectralDegree5(benchmark::State& state) {
  const LaurentPolynomial phi = LaurentPolynomial::para_product(random_stable(5, 6, 0.95));
  for (auto _ : state) benchmark::DoNotOptimize(fesctl::poly::spectral_factorize(phi));
}
BENCHMARK(BM_SpectralDegree5);

// Degree 76: the LQG density (2.46) B B* + rho A A* of the repetitive-control plant.
void BM_SpectralDegree80(benchmark::State& state) {
  const Polynomial A = repetitive(75) * Polynomial{1.0, -0.968};
  const Polynomial B{0.0, 0.0, 0.0, 0.0039};
  const LaurentPolynomial phi = LaurentPolynomial::para_product(B) + LaurentPolynomial::para_product(A) * 0.1;
  for (auto _ : state) benchmark::DoNotOptimize(fesctl::poly::spectral_factorize(phi));
}
BENCHMARK(BM_SpectralDegree80);

// The polynomial counterpart of a 7-state discrete LQR: spectral factor of a degree-7
// density (2.46) followed by the implied Diophantine equation (2.47).
void BM_LqgDesignDegree7(benchmark::State& state) {
  const Polynomial A = random_stable(7, 7, 0.95);
  const Polynomial B = Polynomial{0.0, 0.5, 0.3, -0.1, 0.05};
  const Polynomial C = random_stable(3, 8, 0.5);
  for (auto _ : state) {
    const LaurentPolynomial phi = LaurentPolynomial::para_product(B) + LaurentPolynomial::para_product(A) * 0.1;
    const fesctl::poly::SpectralFactor f = fesctl::poly::spectral_factorize(phi);
    benchmark::DoNotOptimize(fesctl::poly::solve_diophantine(A, B, f.D * C));
  }
}
BENCHMARK(BM_LqgDesignDegree7);

}  // namespace
