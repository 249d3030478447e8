// Model module: the streaming filter's per-sample cost (the real-time path) and the
// analysis behind `fesctl model info`.
#include <benchmark/benchmark.h>

#include <cmath>

#include "fesctl/model/filter.hpp"
#include "fesctl/model/step_info.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace {

using fesctl::model::StreamingFilter;
using fesctl::model::TransferFunction;
using fesctl::poly::Polynomial;

// Box-Jenkins noise filter of order 3 (at 2002 eq. (2) denominators), one sample.
void BM_StreamingFilterStepOrder3(benchmark::State& state) {
  StreamingFilter f(Polynomial{1.0, 0.5, 0.2, 0.1}, Polynomial{1.0, -1.2, 0.5, -0.1});
  double x = 0.0;
  for (auto _ : state) {
    x = std::fma(x, 0.999, 0.001);
    benchmark::DoNotOptimize(f.step(x));
  }
}
BENCHMARK(BM_StreamingFilterStepOrder3);

// Repetitive-control memory 1/(1 - 0.2 q^-75), one sample.
void BM_StreamingFilterStepOrder75(benchmark::State& state) {
  std::vector<double> a(76, 0.0);
  a[0] = 1.0;
  a[75] = -0.2;
  StreamingFilter f(Polynomial{1.0}, Polynomial(a));
  double x = 0.0;
  for (auto _ : state) {
    x = std::fma(x, 0.999, 0.001);
    benchmark::DoNotOptimize(f.step(x));
  }
}
BENCHMARK(BM_StreamingFilterStepOrder75);

// `fesctl model info` for M1: poles, zeros and stepinfo over 1000 samples.
void BM_StepInfoM1(benchmark::State& state) {
  const TransferFunction m1(Polynomial{0.0035}, Polynomial{1.0, -0.985}, 3, 0.05);
  for (auto _ : state) benchmark::DoNotOptimize(fesctl::model::step_info(m1));
}
BENCHMARK(BM_StepInfoM1);

}  // namespace
