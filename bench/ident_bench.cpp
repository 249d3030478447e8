// Identification speed: a 4000-sample ARMAX problem (the size of a 200 s Test PRBS at
// Ts = 50 ms), ARX least squares, Box-Jenkins with the fixed D of Schauer et al. 2002 (2), and
// one RLS update.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>

#include "fesctl/ident/arx.hpp"
#include "fesctl/ident/pem.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/rls.hpp"
#include "fesctl/ident/synthetic.hpp"

namespace {

using namespace fesctl::ident;

Dataset armax_data(int n) {
  PolynomialModel truth;
  truth.structure = ModelStructure::armax;
  truth.A = Polynomial{1.0, -1.5, 0.7};
  truth.B = Polynomial{1.0, 0.5};
  truth.C = Polynomial{1.0, -0.9, 0.14};
  truth.nk = 2;
  truth.Ts_s = 0.05;
  PrbsOptions p;
  p.samples = n;
  p.hold_samples = 3;
  p.seed = 11;
  return simulate_model(truth, prbs(p), 0.5, 21);
}

void BM_Armax4000(benchmark::State& state) {
  const Dataset d = armax_data(4000);
  PemOptions opt;
  opt.multiple_starts = state.range(0) != 0;
  for (auto _ : state) {
    Estimate e = armax(d, ModelOrders{2, 1, 2, 0, 0, 2}, opt);
    benchmark::DoNotOptimize(e.theta.data());
  }
}
BENCHMARK(BM_Armax4000)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Arx4000(benchmark::State& state) {
  const Dataset d = armax_data(4000);
  for (auto _ : state) {
    Estimate e = arx(d, ModelOrders{2, 1, 0, 0, 0, 2});
    benchmark::DoNotOptimize(e.theta.data());
  }
}
BENCHMARK(BM_Arx4000)->Unit(benchmark::kMillisecond);

void BM_BoxJenkinsFixedD4000(benchmark::State& state) {
  const double Ts = 0.05;
  const double fd = 50.0 / 60.0 * 2.0 * std::numbers::pi;
  const Polynomial D = Polynomial{1.0, -1.0} * Polynomial{1.0, -2.0 * std::cos(fd * Ts), 1.0};
  PolynomialModel truth;
  truth.structure = ModelStructure::bj;
  truth.B = Polynomial{0.0035};
  truth.F = Polynomial{1.0, -0.985};
  truth.C = Polynomial{1.0, -0.6};
  truth.D = D;
  truth.nk = 3;
  truth.Ts_s = Ts;
  PrbsOptions p;
  p.samples = 4000;
  p.hold_samples = 50;
  p.amplitude = 60.0;
  const Dataset d = simulate_model(truth, prbs(p), 0.05, 8);
  PemOptions opt;
  opt.fixed_D = D;
  for (auto _ : state) {
    Estimate e = bj(d, ModelOrders{0, 0, 1, 0, 1, 3}, opt);
    benchmark::DoNotOptimize(e.theta.data());
  }
}
BENCHMARK(BM_BoxJenkinsFixedD4000)->Unit(benchmark::kMillisecond);

void BM_RlsUpdate(benchmark::State& state) {
  RlsOptions o;
  o.parameters = 4;
  o.forgetting_factor = 0.99;
  RecursiveLeastSquares rls(o);
  std::array<double, 4> phi{0.1, -0.2, 0.3, 1.0};
  double y = 0.5;
  for (auto _ : state) {
    phi[0] = -phi[0];
    benchmark::DoNotOptimize(rls.update(phi, y));
  }
}
BENCHMARK(BM_RlsUpdate);

}  // namespace
