// The lock-free hand-offs between the loop and the port / recorder threads
// (base/spsc_ring.hpp, base/latest_value.hpp): what one call costs the loop's thread.
#include <benchmark/benchmark.h>

#include <array>

#include "fesctl/base/latest_value.hpp"
#include "fesctl/base/spsc_ring.hpp"

namespace {

using namespace fesctl;

// A channel-list update's size (8 channels of current, pulse width, mode).
struct Update {
  std::array<double, 24> values{};
};

// One push and one pop on the same thread (the cost without contention).
void BM_SpscRingPushPop(benchmark::State& state) {
  base::SpscRing<Update> ring(16);
  Update u;
  for (auto _ : state) {
    u.values[0] += 1.0;
    benchmark::DoNotOptimize(ring.try_push(u));
    benchmark::DoNotOptimize(ring.try_pop(u));
  }
}
BENCHMARK(BM_SpscRingPushPop);

// A write and a read of a crank-sample-sized value.
void BM_LatestValueWriteRead(benchmark::State& state) {
  base::LatestValue<Update> v;
  Update u;
  for (auto _ : state) {
    u.values[0] += 1.0;
    v.write(u);
    benchmark::DoNotOptimize(v.read());
  }
}
BENCHMARK(BM_LatestValueWriteRead);

}  // namespace
