// Rst::step and RepetitiveRst::step cost (one controller sample). Results: README (2-core x86_64 sandbox).
#include <benchmark/benchmark.h>

#include <optional>

#include "fesctl/control/repetitive_rst.hpp"
#include "fesctl/control/rst.hpp"
#include "fesctl/control/self_tuning_torque.hpp"
#include "fesctl/design/design.hpp"

namespace {

using namespace fesctl;

void run(benchmark::State& state, const design::Design& d) {
  control::Rst c(d.rst);
  double y = 40.0;
  for (auto _ : state) {
    const double u = c.step(50.0, y);
    y = 0.985 * y + 0.0035 * u * 0.015;  // keep the inputs changing
    benchmark::DoNotOptimize(u);
  }
  state.counters["coefficients"] = static_cast<double>(c.capacity());
}

void BM_RstStepLqgCadence(benchmark::State& state) {  // 8 coefficients
  const model::TransferFunction plant(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
  design::DesignSpec s;
  s.method = design::Method::lqg;
  s.Sd = {design::WeightingFactor::sinusoid(5.24)};
  s.u_min = 0.0;
  s.u_max = 500.0;
  run(state, design::synthesize(plant, s));
}
BENCHMARK(BM_RstStepLqgCadence);

design::Design motor_with_repetitive() {  // examples/design/motor_cadence_repetitive.toml
  const model::TransferFunction plant(poly::Polynomial{0.3217}, poly::Polynomial{1.0, -0.4576}, 3, 0.02);
  design::DesignSpec s;
  s.method = design::Method::pole_placement;
  s.Sd = {design::WeightingFactor::nyquist()};
  s.separation = design::Separation::incomplete;
  s.reference_rise_time_s = 0.10;
  s.observer_rise_time_s = 0.08;
  s.repetitive = design::RepetitiveSpec{};
  s.repetitive->period_samples = 75;
  s.repetitive->q_filter = design::QFilter::fir3;
  s.u_min = 0.0;
  s.u_max = 100.0;
  return design::synthesize(plant, s);
}

void BM_RstStepMotorWithRepetitive(benchmark::State& state) {  // dense, 82 coefficients (N = 75)
  run(state, motor_with_repetitive());
}
BENCHMARK(BM_RstStepMotorWithRepetitive);

void BM_RepetitiveRstStepMotor(benchmark::State& state) {  // structured: delay line + short filters
  const design::Design d = motor_with_repetitive();
  control::RepetitiveRst c(control::prepare_repetitive_rst_law(d.feedback_rst, *d.repetitive));
  double y = 40.0;
  for (auto _ : state) {
    const double u = c.step(50.0, y);
    y = 0.4576 * y + 0.3217 * u * 0.1;  // keep the inputs changing
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_RepetitiveRstStepMotor);

// Plug-in redesign for a new N (the reference cadence changed, (5.33)): the law of the same
// loop with the delays of the new N, swapped into the running controller (set_law). Against it
// the full design for that N (feedback, plug-in (2.66), combined RST and the law).
void BM_RepetitiveRedesignForNewPeriod(benchmark::State& state) {
  const design::Design d = motor_with_repetitive();
  control::RepetitiveRst c(control::prepare_repetitive_rst_law(d.feedback_rst, *d.repetitive), 100);
  const control::RepetitiveRstLaw base = c.law();
  int N = 60;
  for (auto _ : state) {
    const std::optional<control::RepetitiveRstLaw> law = control::repetitive_rst_law_for_period(base, N);
    benchmark::DoNotOptimize(c.set_law(*law));
    N = N == 60 ? 75 : 60;  // 50 and 40 rpm
  }
}
BENCHMARK(BM_RepetitiveRedesignForNewPeriod)->Unit(benchmark::kMicrosecond);

void BM_RepetitiveFullDesignForNewPeriod(benchmark::State& state) {
  const model::TransferFunction plant(poly::Polynomial{0.3217}, poly::Polynomial{1.0, -0.4576}, 3, 0.02);
  design::DesignSpec s;
  s.method = design::Method::pole_placement;
  s.Sd = {design::WeightingFactor::nyquist()};
  s.separation = design::Separation::incomplete;
  s.reference_rise_time_s = 0.10;
  s.observer_rise_time_s = 0.08;
  s.repetitive = design::RepetitiveSpec{};
  s.repetitive->q_filter = design::QFilter::fir3;
  s.u_min = 0.0;
  s.u_max = 100.0;
  int N = 60;
  for (auto _ : state) {
    s.repetitive->period_samples = N;
    const design::Design d = design::synthesize(plant, s);
    benchmark::DoNotOptimize(control::prepare_repetitive_rst_law(d.feedback_rst, *d.repetitive));
    N = N == 60 ? 75 : 60;
  }
}
BENCHMARK(BM_RepetitiveFullDesignForNewPeriod)->Unit(benchmark::kMicrosecond);

// The per-revolution redesign of the self-tuning torque controller (§6.4, target <= 5 us).
void BM_SelfTuningTorqueRedesign(benchmark::State& state) {
  const double a_r = control::rise_time_pole(6.0), a_o = control::rise_time_pole(4.0);
  control::TorqueRst d;
  double b = 0.02;
  for (auto _ : state) {
    benchmark::DoNotOptimize(control::design_torque_rst(b, a_r, a_o, d));
    benchmark::DoNotOptimize(d);
    b = b < 0.03 ? b + 1e-6 : 0.02;  // keep the input changing
  }
}
BENCHMARK(BM_SelfTuningTorqueRedesign);

// One revolution of the controller: RLS (6.7)-(6.9), redesign, bumpless coefficient change,
// RST step.
void BM_SelfTuningTorqueStep(benchmark::State& state) {
  control::SelfTuningTorqueSettings s;
  s.threshold_us = 120.0;
  control::SelfTuningTorqueController c(s);
  double u = s.threshold_us;
  for (auto _ : state) {
    u = c.step(2.435, 0.02 * (u - s.threshold_us));
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_SelfTuningTorqueStep);

}  // namespace
