// Stimulation pattern decisions (real-time path) and the geometry analysis.
#include <benchmark/benchmark.h>

#include <array>

#include "fesctl/stim/rider_geometry.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace {

using namespace fesctl;

void BM_PatternDecideSixChannels(benchmark::State& state) {
  stim::StimulationPattern pattern(stim::propose_pattern(stim::RiderGeometry{}));
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> out{};
  double angle = 0.0;
  for (auto _ : state) {
    angle += 0.26;
    benchmark::DoNotOptimize(pattern.decide(angle, 50.0, 300.0, out));
  }
}
BENCHMARK(BM_PatternDecideSixChannels);

void BM_JointIntervalsFromGeometry(benchmark::State& state) {
  const stim::RiderGeometry g;
  for (auto _ : state) benchmark::DoNotOptimize(stim::joint_intervals(g));
}
BENCHMARK(BM_JointIntervalsFromGeometry)->Unit(benchmark::kMicrosecond);

}  // namespace
