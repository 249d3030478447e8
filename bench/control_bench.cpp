// Rst::step and RepetitiveRst::step cost (one controller sample). Results: README (2-core x86_64 sandbox).
#include <benchmark/benchmark.h>

#include "fesctl/control/repetitive_rst.hpp"
#include "fesctl/control/rst.hpp"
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

}  // namespace
