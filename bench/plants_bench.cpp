// Virtual FES cyclist: simulated time per wall time (README: one hour of cycling).
#include <benchmark/benchmark.h>

#include <array>

#include "fesctl/plants/cycling_run.hpp"
#include "fesctl/plants/virtual_cyclist.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace {

using namespace fesctl;

// One hour of S1 at 300 us with its Table 6.1 pattern, decisions every 50 ms, RK4 at the
// subject's integration step (arg 0: 1 ms, arg 1: 2 ms).
void BM_VirtualCyclistOneHour(benchmark::State& state) {
  plants::VirtualSubject s = plants::subject_preset("S1");
  if (state.range(0) == 1) s.cyclist.integration_step_s = 0.002;
  for (auto _ : state) {
    plants::VirtualCyclist cyclist(s.cyclist, 1);
    stim::StimulationPattern pattern(s.pattern);
    std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses{};
    cyclist.start(0.0, 50.0);
    for (int k = 0; k < 72000; ++k) {
      pattern.decide(cyclist.crank_angle_rad(), cyclist.cadence_rpm(), 300.0, pulses);
      cyclist.advance(0.05, pulses);
    }
    benchmark::DoNotOptimize(cyclist.true_cadence_rpm());
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(3600.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VirtualCyclistOneHour)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One 50 ms step (pattern decision + 50 integration steps).
void BM_VirtualCyclistStep50ms(benchmark::State& state) {
  const plants::VirtualSubject s = plants::subject_preset("S2");
  plants::VirtualCyclist cyclist(s.cyclist, 1);
  stim::StimulationPattern pattern(s.pattern);
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses{};
  cyclist.start(0.0, 50.0);
  for (auto _ : state) {
    pattern.decide(cyclist.crank_angle_rad(), cyclist.cadence_rpm(), 300.0, pulses);
    cyclist.advance(0.05, pulses);
  }
  benchmark::DoNotOptimize(cyclist.true_cadence_rpm());
}
BENCHMARK(BM_VirtualCyclistStep50ms)->Unit(benchmark::kMicrosecond);

// Building a cyclist (linkage table of 1024 samples).
void BM_VirtualCyclistConstruct(benchmark::State& state) {
  const plants::CyclistParameters p = plants::cyclist_preset("S1");
  for (auto _ : state) {
    plants::VirtualCyclist cyclist(p, 1);
    benchmark::DoNotOptimize(cyclist.time_s());
  }
}
BENCHMARK(BM_VirtualCyclistConstruct)->Unit(benchmark::kMillisecond);

}  // namespace
