// Runtime loop costs: one tick of the cadence loop (sense, supervise, RST step, pattern
// decision, limits, update, record) on devices that cost nothing, the recorder's append,
// and one simulated tick with the virtual cyclist (what bounds the session's speed).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "fesctl/control/rst.hpp"
#include "fesctl/plants/virtual_cyclist.hpp"
#include "fesctl/runtime/cadence_loop.hpp"
#include "fesctl/runtime/rst_command.hpp"
#include "fesctl/runtime/stim_pattern_adapter.hpp"
#include "fesctl/simulation/simulated_devices.hpp"

namespace {

using namespace fesctl;

class NullStimulator final : public devices::Stimulator {
 public:
  void start(const devices::ChannelListConfig&) override {}
  void update(std::span<const devices::ChannelPulse>) noexcept override { ++s_.updates_sent; }
  void stop() noexcept override {}
  devices::StimulatorStatus status() const noexcept override { return s_; }
  devices::StimulatorStatus s_;
};

class TurningCrank final : public devices::Ergometer {
 public:
  devices::CrankSample read() noexcept override {
    angle_ = std::fmod(angle_ + 0.26, 6.283185307179586);
    return {0.0, angle_, 50.0, 0.0, 0.0, true, ++seq_};
  }
  void set_resistance(double) noexcept override {}
  void set_mode(devices::ErgometerMode) noexcept override {}
  void set_motor_cadence_rpm(double) noexcept override {}
  bool faulted() const noexcept override { return false; }
  double angle_ = 0.0;
  std::uint32_t seq_ = 0;
};

design::RstPolynomials cadence_like_rst() {
  // R, S, T of the size an LQG cadence controller with S_d has (deg 6-8)
  design::RstPolynomials p;
  p.R = poly::Polynomial{1.0, -1.2, 0.3, 0.1, -0.05, 0.01, 0.0, 0.0};
  p.S = poly::Polynomial{20.0, -35.0, 16.0, 1.0, -1.5, 0.4};
  p.T = poly::Polynomial{0.9, -1.4, 0.6, -0.05};
  p.A_aw = poly::Polynomial{1.0, -0.9, 0.2};
  p.u_min = 0.0;
  p.u_max = 500.0;
  p.Ts_s = 0.05;
  return p;
}

stim::PatternSettings six_channel_pattern() {
  stim::PatternSettings ps;
  const double deg = 3.141592653589793 / 180.0;
  const double intervals[6][2] = {{55, 155}, {235, 335}, {190, 265}, {10, 85}, {90, 180}, {270, 0}};
  for (int i = 0; i < 6; ++i) {
    stim::ChannelSettings c;
    c.name = "ch" + std::to_string(i);
    c.channel = i;
    c.start_rad = intervals[i][0] * deg;
    c.stop_rad = intervals[i][1] * deg;
    c.current_mA = 80.0;
    ps.channels.push_back(c);
  }
  return ps;
}

void BM_CadenceLoopTick(benchmark::State& state) {
  NullStimulator stim;
  TurningCrank crank;
  runtime::ManualClock clock;
  stim::StimulationPattern pattern(six_channel_pattern());
  runtime::StimPatternAdapter adapter(pattern);
  runtime::CadenceLoop loop({stim, crank}, clock, adapter, runtime::LoopOptions{0.05, 1, 6, nullptr});
  control::Rst rst(cadence_like_rst());
  runtime::RstCommand cmd(rst);
  const runtime::StepSchedule ref(50.0, {{1e6, 60.0}}), res(1.0);
  runtime::TestProgram test{cmd, ref, res, 1e12};
  runtime::SafetySupervisor sup{runtime::SafetyLimits{}};
  runtime::RecorderOptions ro;
  ro.csv_path = (std::filesystem::temp_directory_path() / "fesctl_bench_loop.csv").string();
  ro.capacity_rows = 0;  // journal only: the benchmark runs for millions of ticks
  runtime::SignalRecorder rec(runtime::CadenceLoop::channel_names(6), ro);
  runtime::TimingStatistics timing;
  loop.begin(0.0, timing);
  for (auto _ : state) benchmark::DoNotOptimize(loop.tick(test, sup, state.range(0) ? &rec : nullptr));
}
BENCHMARK(BM_CadenceLoopTick)->Arg(0)->Arg(1)->ArgName("recorded");

void BM_RecorderAppend(benchmark::State& state) {
  runtime::RecorderOptions ro;
  ro.csv_path = (std::filesystem::temp_directory_path() / "fesctl_bench_rec.csv").string();
  runtime::SignalRecorder rec(runtime::CadenceLoop::channel_names(6), ro);
  std::vector<double> row(rec.channel_count(), 0.0);
  double t = 0.0;
  for (auto _ : state) {
    row[0] = t;
    row[2] = 50.0 + std::sin(t);
    t += 0.05;
    rec.append(row);
  }
}
BENCHMARK(BM_RecorderAppend);

void BM_SimulatedTick(benchmark::State& state) {
  simulation::SimulatedWorld world(plants::VirtualCyclist::preset("S1", 1));
  world.cyclist().start(0.0, 50.0);
  simulation::SimulatedStimulator stim(world);
  simulation::SimulatedErgometer erg(world);
  devices::ChannelListConfig cfg;
  for (int i = 0; i < 6; ++i) cfg.active[i] = true;
  stim.start(cfg);
  std::vector<devices::ChannelPulse> p(6, devices::ChannelPulse{80.0, 300.0});
  double t = 0.0;
  for (auto _ : state) {
    const devices::CrankSample s = erg.read();
    benchmark::DoNotOptimize(s);
    stim.update(p);
    t += 0.05;
    world.advance_to(t);
  }
}
BENCHMARK(BM_SimulatedTick);

}  // namespace
