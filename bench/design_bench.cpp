// Controller design speed: the self-tuning controller of Schauer thesis §6.4 redesigns every crank
// cycle, so synthesis must take microseconds. Results: README (2-core x86_64 sandbox).
#include <benchmark/benchmark.h>

#include "fesctl/design/design.hpp"

namespace {

using namespace fesctl;

model::TransferFunction torque_plant() {  // (6.10): b q^-1, one crank cycle per sample
  return model::TransferFunction(poly::Polynomial{0.05}, poly::Polynomial{1.0}, 1, 1.5);
}

design::DesignSpec torque_spec() {  // §6.4: R̄_d = 1 - q^-1, S̄_d = 1 + q^-1, first-order A_r, A_o
  design::DesignSpec s;
  s.method = design::Method::pole_placement;
  s.Sd = {design::WeightingFactor::nyquist()};
  s.separation = design::Separation::incomplete;
  s.reference_rise_time_s = 9.0;
  s.observer_rise_time_s = 6.0;
  s.reference_order = 1;
  s.observer_order = 1;
  s.anti_windup = design::AntiWindup::deadbeat;
  return s;
}

// Degree-5 plant: A with five stable poles, B of degree 1, nk = 2.
model::TransferFunction degree5_plant() {
  const poly::Polynomial A = poly::Polynomial::from_roots({0.9, 0.8, {0.6, 0.3}, {0.6, -0.3}, -0.2});
  return model::TransferFunction(poly::Polynomial{0.1, 0.05}, A, 2, 0.05);
}

void BM_SynthesizeSelfTuningTorque(benchmark::State& state) {
  const auto plant = torque_plant();
  const auto spec = torque_spec();
  for (auto _ : state) benchmark::DoNotOptimize(design::synthesize(plant, spec));
}
BENCHMARK(BM_SynthesizeSelfTuningTorque);

void BM_SynthesizeMotorPolePlacement(benchmark::State& state) {  // thesis §5.7, deg Ā_cl <= 5
  const model::TransferFunction plant(poly::Polynomial{0.3217}, poly::Polynomial{1.0, -0.4576}, 3, 0.02);
  design::DesignSpec s;
  s.method = design::Method::pole_placement;
  s.Sd = {design::WeightingFactor::nyquist()};
  s.separation = design::Separation::incomplete;
  s.reference_rise_time_s = 0.10;
  s.observer_rise_time_s = 0.08;
  for (auto _ : state) benchmark::DoNotOptimize(design::synthesize(plant, s));
}
BENCHMARK(BM_SynthesizeMotorPolePlacement);

void BM_SynthesizePolePlacementDegree5(benchmark::State& state) {
  const auto plant = degree5_plant();
  design::DesignSpec s;
  s.method = design::Method::pole_placement;
  s.separation = design::Separation::incomplete;
  s.reference_rise_time_s = 0.5;
  s.observer_rise_time_s = 0.3;
  for (auto _ : state) benchmark::DoNotOptimize(design::synthesize(plant, s));
}
BENCHMARK(BM_SynthesizePolePlacementDegree5);

void BM_SynthesizeLqgDegree5(benchmark::State& state) {
  const auto plant = degree5_plant();
  design::DesignSpec s;
  s.method = design::Method::lqg;
  s.rho = 0.1;
  s.observer_rise_time_s = 0.3;
  s.reference_rise_time_s = 0.5;
  for (auto _ : state) benchmark::DoNotOptimize(design::synthesize(plant, s));
}
BENCHMARK(BM_SynthesizeLqgDegree5);

void BM_SynthesizeLqgCadenceM1(benchmark::State& state) {  // Schauer et al., at 2002,, isotonic session
  const model::TransferFunction plant(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
  design::DesignSpec s;
  s.method = design::Method::lqg;
  s.Sd = {design::WeightingFactor::sinusoid(5.24)};
  s.rho = 0.1;
  s.observer_rise_time_s = 1.0;
  s.reference_rise_time_s = 2.0;
  for (auto _ : state) benchmark::DoNotOptimize(design::synthesize(plant, s));
}
BENCHMARK(BM_SynthesizeLqgCadenceM1);

void BM_DesignAndAnalyseLqgCadenceM1(benchmark::State& state) {
  const model::TransferFunction plant(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
  design::DesignSpec s;
  s.method = design::Method::lqg;
  s.Sd = {design::WeightingFactor::sinusoid(5.24)};
  for (auto _ : state) benchmark::DoNotOptimize(design::design_controller(plant, s));
}
BENCHMARK(BM_DesignAndAnalyseLqgCadenceM1)->Unit(benchmark::kMicrosecond);

design::Design m1_design() {  // the design of BM_DesignAndAnalyseLqgCadenceM1
  const model::TransferFunction plant(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
  design::DesignSpec s;
  s.method = design::Method::lqg;
  s.Sd = {design::WeightingFactor::sinusoid(5.24)};
  return design::synthesize(plant, s);
}

// The loop analysis alone: everything design_controller adds to synthesize.
void BM_AnalyseLqgCadenceM1(benchmark::State& state) {
  const design::Design d = m1_design();
  for (auto _ : state) benchmark::DoNotOptimize(design::analyze(d));
}
BENCHMARK(BM_AnalyseLqgCadenceM1)->Unit(benchmark::kMicrosecond);

// Margins from the exact crossings (ClosedLoop::margins()) against the grid method they replace.
void BM_MarginsExactM1(benchmark::State& state) {
  const design::Design d = m1_design();
  const design::ClosedLoop loop(d.plant, d.feedback_rst);
  for (auto _ : state) benchmark::DoNotOptimize(loop.margins());
}
BENCHMARK(BM_MarginsExactM1)->Unit(benchmark::kMicrosecond);

void BM_MarginsGridM1(benchmark::State& state) {
  const design::Design d = m1_design();
  const design::ClosedLoop loop(d.plant, d.feedback_rst);
  for (auto _ : state) benchmark::DoNotOptimize(loop.margins(2000));
}
BENCHMARK(BM_MarginsGridM1)->Unit(benchmark::kMicrosecond);

void BM_ClosedLoopPolesM1(benchmark::State& state) {
  const design::Design d = m1_design();
  const design::ClosedLoop loop(d.plant, d.rst);
  for (auto _ : state) benchmark::DoNotOptimize(loop.poles());
}
BENCHMARK(BM_ClosedLoopPolesM1)->Unit(benchmark::kMicrosecond);

void BM_ReferenceStepM1(benchmark::State& state) {
  const design::Design d = m1_design();
  const design::ClosedLoop loop(d.plant, d.rst);
  for (auto _ : state) benchmark::DoNotOptimize(loop.reference_step());
}
BENCHMARK(BM_ReferenceStepM1)->Unit(benchmark::kMicrosecond);

}  // namespace
