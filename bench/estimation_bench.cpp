// CrankEkf::step cost (one 5 ms filter step, thesis (5.23)-(5.26)) and the sector-disk
// decoder's event. Results: docs/ergometer.md (2-core x86_64 sandbox).
#include <benchmark/benchmark.h>

#include "fesctl/estimation/crank_ekf.hpp"
#include "fesctl/estimation/sector_disk.hpp"

namespace {

using namespace fesctl::estimation;

void BM_CrankEkfStepConfiguration1(benchmark::State& state) {
  // Every 4th step a serial sample (50 Hz), every 50th a sector border: the mix of Test A.
  CrankEkf f(CrankEkfParameters::configuration1());
  long l = 0;
  for (auto _ : state) {
    f.step({l % 4 == 0, 40.0, 2.0, l % 50 == 0, 20.0 * static_cast<double>(l % 18)});
    benchmark::DoNotOptimize(f.estimate());
    ++l;
  }
}
BENCHMARK(BM_CrankEkfStepConfiguration1);

void BM_CrankEkfStepAllMeasurements(benchmark::State& state) {  // the worst case: 3 rows
  CrankEkf f(CrankEkfParameters::configuration2());
  long l = 0;
  for (auto _ : state) {
    f.step({true, 40.0, 2.0, true, static_cast<double>(l % 360)});
    benchmark::DoNotOptimize(f.estimate());
    ++l;
  }
}
BENCHMARK(BM_CrankEkfStepAllMeasurements);

void BM_SectorDiskEvent(benchmark::State& state) {
  SectorDiskDecoder d{SectorDiskParameters{}};
  const double sizes[6] = {20, 40, 60, 80, 70, 90};
  double t = 0.0;
  int s = 0;
  for (auto _ : state) {
    t += sizes[s] / 240.0;
    s = (s + 1) % 6;
    benchmark::DoNotOptimize(d.on_sector_change(t, s % 2 == 0, 1));
  }
}
BENCHMARK(BM_SectorDiskEvent);

}  // namespace
