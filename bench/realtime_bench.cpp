// The real-time steps of one 5 ms ergometer tick side by side, in one program: the RST step of
// the M1 cadence controller, the structured plug-in RST step of the motor controller (N = 75),
// the crank EKF step (thesis (5.23)-(5.26)) and the stimulation-pattern decision. Each allocates
// nothing (their tests hold the malloc-level guard: rst_test, repetitive_rst_test,
// crank_ekf_test, stimulation_pattern_test).
#include <benchmark/benchmark.h>

#include <array>
#include <numbers>

#include "fesctl/control/repetitive_rst.hpp"
#include "fesctl/control/rst.hpp"
#include "fesctl/design/design.hpp"
#include "fesctl/estimation/crank_ekf.hpp"
#include "fesctl/stim/rider_geometry.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace {

using namespace fesctl;

void BM_Tick_RstStepM1(benchmark::State& state) {
  const model::TransferFunction plant(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
  design::DesignSpec s;
  s.method = design::Method::lqg;
  s.Sd = {design::WeightingFactor::sinusoid(5.24)};
  s.u_min = 0.0;
  s.u_max = 500.0;
  control::Rst c(design::synthesize(plant, s).rst);
  double y = 40.0;
  for (auto _ : state) {
    const double u = c.step(50.0, y);
    y = 0.985 * y + 0.0035 * u * 0.015;
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_Tick_RstStepM1);

void BM_Tick_RepetitiveRstStepMotor(benchmark::State& state) {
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
  const design::Design d = design::synthesize(plant, s);
  control::RepetitiveRst c(control::prepare_repetitive_rst_law(d.feedback_rst, *d.repetitive));
  double y = 40.0;
  for (auto _ : state) {
    const double u = c.step(50.0, y);
    y = 0.4576 * y + 0.3217 * u * 0.1;
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_Tick_RepetitiveRstStepMotor);

void BM_Tick_CrankEkfStep(benchmark::State& state) {  // the measurement mix of Test A
  estimation::CrankEkf f(estimation::CrankEkfParameters::configuration1());
  long l = 0;
  for (auto _ : state) {
    f.step({l % 4 == 0, 40.0, 2.0, l % 50 == 0, 20.0 * static_cast<double>(l % 18)});
    benchmark::DoNotOptimize(f.estimate());
    ++l;
  }
}
BENCHMARK(BM_Tick_CrankEkfStep);

void BM_Tick_PatternDecision(benchmark::State& state) {  // 50 rpm: 0.0262 rad per 5 ms tick
  stim::StimulationPattern pattern(stim::propose_pattern(stim::RiderGeometry{}));
  std::array<stim::ChannelPulse, stim::kMaxStimChannels> out{};
  double angle = 0.0;
  for (auto _ : state) {
    angle += 50.0 / 60.0 * 2.0 * std::numbers::pi * 0.005;
    if (angle >= 2.0 * std::numbers::pi) angle -= 2.0 * std::numbers::pi;
    benchmark::DoNotOptimize(pattern.decide(angle, 50.0, 300.0, out));
  }
}
BENCHMARK(BM_Tick_PatternDecision);

}  // namespace
