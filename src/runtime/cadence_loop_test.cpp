#include "fesctl/runtime/cadence_loop.hpp"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "fesctl/runtime/fake_devices_test_support.hpp"
#include "test_output_dir.hpp"

namespace fesctl::runtime {
namespace {

using testing::FakeErgometer;
using testing::FakeStimulator;

/// Stimulates channel 0 with the uniform pulse width when the crank angle is in the first
/// half turn, channel 1 in the second (a minimal pattern, enough to see the plumbing).
class HalfTurnPattern final : public PulsePattern {
 public:
  void decide(double angle_rad, double, double w_us,
              std::span<devices::ChannelPulse> pulses) noexcept override {
    ++calls;
    for (auto& p : pulses) p = {80.0, 0.0, devices::PulseMode::single};
    pulses[angle_rad < M_PI ? 0 : 1].pulse_width_us = w_us;
  }
  int calls = 0;
};

/// Counts its calls and returns a fixed value.
class CountingCommand final : public IntensityCommand {
 public:
  explicit CountingCommand(double w) : w_(w) {}
  double pulse_width_us(const CommandInputs& in) noexcept override {
    ++calls;
    last = in;
    return w_;
  }
  void applied(double w) noexcept override { last_applied = w; }
  double w_;
  int calls = 0;
  CommandInputs last;
  double last_applied = -1.0;
};

devices::ChannelListConfig config_2ch() {
  devices::ChannelListConfig c;
  c.active = {true, true};
  c.main_period_ms = 50.0;
  return c;
}

struct Rig {
  FakeStimulator stim;
  FakeErgometer erg;
  ManualClock clock;
  HalfTurnPattern pattern;
  LoopOptions options;
  Rig() {
    options.channel_count = 2;
    options.controller_every = 2;  // e.g. stimulation 40 Hz, controller 20 Hz
    options.stim_period_s = 0.05;
  }
};

TEST(CadenceLoop, RunsTheTestForItsDurationAtTwoRates) {
  Rig rig;
  CadenceLoop loop({rig.stim, rig.erg}, rig.clock, rig.pattern, rig.options);
  CountingCommand cmd(250.0);
  const StepSchedule ref(40.0, {{0.5, 60.0}});
  const StepSchedule res(1.0, {{0.3, 2.0}});
  TrialProgram test{cmd, ref, res, 1.0};
  SafetySupervisor sup{SafetyLimits{}};
  const std::vector<double> currents = {80.0, 80.0};
  const LoopResult r = loop.run(test, sup, config_2ch(), currents, nullptr);
  EXPECT_EQ(r.ticks, 21);  // t = 0, 0.05, ..., 1.0 (the last tick stops)
  EXPECT_TRUE(r.completed());
  EXPECT_NEAR(rig.clock.now_s(), 1.0, 1e-12);
  EXPECT_EQ(rig.pattern.calls, 21);
  EXPECT_EQ(cmd.calls, 11);  // every second tick
  EXPECT_DOUBLE_EQ(cmd.last.reference_rpm, 60.0);
  EXPECT_DOUBLE_EQ(cmd.last_applied, 0.0);  // the last tick is the end-of-test stop
  EXPECT_EQ(rig.stim.starts, 1);
  EXPECT_GE(rig.stim.stops, 1);
  EXPECT_EQ(rig.stim.status().updates_sent, 20u);
  EXPECT_DOUBLE_EQ(rig.erg.resistance, 2.0);
  EXPECT_EQ(rig.erg.resistance_sets, 2);  // only when it changes
  EXPECT_EQ(r.timing.compute_s().count, 21);
  EXPECT_DOUBLE_EQ(r.timing.lateness_s().max, 0.0);  // simulated clock
}

TEST(CadenceLoop, SupervisorStopReachesTheStimulatorAndIsRecorded) {
  Rig rig;
  rig.options.controller_every = 1;
  CadenceLoop loop({rig.stim, rig.erg}, rig.clock, rig.pattern, rig.options);
  CountingCommand cmd(250.0);
  const StepSchedule ref(50.0), res(1.0);
  TrialProgram test{cmd, ref, res, 5.0};
  SafetySupervisor sup{SafetyLimits{}};
  const std::vector<double> currents = {80.0, 80.0};
  rig.erg.advance_sequence = false;  // the sensor freezes from the first sample on
  RecorderOptions ro;
  ro.csv_path = (fesctl::test::fresh_output_dir("loop_stale") / "loop.csv").string();
  ro.capacity_rows = 200;
  SignalRecorder rec(CadenceLoop::channel_names(2), ro);
  const LoopResult r = loop.run(test, sup, config_2ch(), currents, &rec);
  EXPECT_EQ(r.stop_reason, StopReason::stale_sensor);
  EXPECT_NEAR(r.stop_time_s, 0.30, 1e-9);  // first tick older than 0.25 s
  EXPECT_EQ(r.ticks, 7);
  EXPECT_FALSE(rig.stim.status().running);
  ASSERT_EQ(rec.rows(), 7u);
  const auto stopped = rec.column("stopped");
  EXPECT_EQ(stopped[5], 0.0);
  EXPECT_EQ(stopped[6], static_cast<double>(StopReason::stale_sensor));
  EXPECT_EQ(rec.column("pulse_width_us")[6], 0.0);
  EXPECT_EQ(rec.column("pulse_width_us")[5], 250.0);
}

TEST(CadenceLoop, OperatorStopLatchesAtTheNextTick) {
  Rig rig;
  CadenceLoop loop({rig.stim, rig.erg}, rig.clock, rig.pattern, rig.options);
  CountingCommand cmd(100.0);
  const StepSchedule ref(50.0), res(1.0);
  TrialProgram test{cmd, ref, res, 10.0};
  SafetySupervisor sup{SafetyLimits{}};
  TimingStatistics timing;
  loop.begin(0.0, timing);
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(loop.tick(test, sup, nullptr));
  loop.request_operator_stop();
  EXPECT_FALSE(loop.tick(test, sup, nullptr));
  EXPECT_EQ(sup.stop_reason(), StopReason::operator_stop);
  EXPECT_DOUBLE_EQ(sup.stop_time_s(), 0.25);
  EXPECT_EQ(rig.stim.stops, 1);
}

TEST(CadenceLoop, AnExternalStopFlagActsAsOperatorStop) {
  Rig rig;
  std::atomic<bool> flag{false};
  rig.options.stop_flag = &flag;
  CadenceLoop loop({rig.stim, rig.erg}, rig.clock, rig.pattern, rig.options);
  CountingCommand cmd(100.0);
  const StepSchedule ref(50.0), res(1.0);
  TrialProgram test{cmd, ref, res, 10.0};
  SafetySupervisor sup{SafetyLimits{}};
  TimingStatistics timing;
  loop.begin(0.0, timing);
  ASSERT_TRUE(loop.tick(test, sup, nullptr));
  flag.store(true);  // e.g. from a SIGINT handler
  EXPECT_FALSE(loop.tick(test, sup, nullptr));
  EXPECT_EQ(sup.stop_reason(), StopReason::operator_stop);
}

TEST(CadenceLoop, DeviceFaultStopsStimulation) {
  Rig rig;
  CadenceLoop loop({rig.stim, rig.erg}, rig.clock, rig.pattern, rig.options);
  CountingCommand cmd(100.0);
  const StepSchedule ref(50.0), res(1.0);
  TrialProgram test{cmd, ref, res, 10.0};
  SafetySupervisor sup{SafetyLimits{}};
  TimingStatistics timing;
  loop.begin(0.0, timing);
  ASSERT_TRUE(loop.tick(test, sup, nullptr));
  rig.stim.status_.fault = devices::StimulatorFault::device_error;
  EXPECT_FALSE(loop.tick(test, sup, nullptr));
  EXPECT_EQ(sup.stop_reason(), StopReason::stimulator_fault);
  // the pulses sent before the fault carried the command, after it nothing is sent
  EXPECT_EQ(rig.stim.status().updates_sent, 1u);
  EXPECT_DOUBLE_EQ(rig.stim.last[0].pulse_width_us + rig.stim.last[1].pulse_width_us, 100.0);
}

TEST(CadenceLoop, AnEventTriggeredControllerRunsOncePerCrankRevolution) {
  // The crank advances 0.3 rad a tick (a revolution every 2 pi / 0.3 = 20.9 ticks): in
  // 100 ticks it completes floor(99 * 0.3 / 2 pi) = 4 revolutions (by hand), so the
  // command runs at tick 0 and at the 4 ticks where the angle wrapped -- 5 calls -- and
  // sees the whole crank sample.
  Rig rig;
  rig.options.controller_trigger = ControllerTrigger::each_revolution;
  CadenceLoop loop({rig.stim, rig.erg}, rig.clock, rig.pattern, rig.options);
  CountingCommand cmd(120.0);
  const StepSchedule ref(50.0), res(1.0);
  TrialProgram test{cmd, ref, res, 100.0};
  SafetySupervisor sup{SafetyLimits{}};
  TimingStatistics timing;
  loop.begin(0.0, timing);
  rig.erg.next.torque_Nm = 3.5;
  rig.erg.next.power_W = 18.0;
  for (int k = 0; k < 100; ++k) {
    rig.erg.next.t_s = k * rig.options.stim_period_s;
    rig.erg.next.angle_rad = std::fmod(0.3 * k, 2.0 * M_PI);
    ASSERT_TRUE(loop.tick(test, sup, nullptr)) << k;
  }
  EXPECT_EQ(cmd.calls, 5);
  EXPECT_EQ(cmd.last.revolutions, 4);
  EXPECT_EQ(cmd.last.torque_Nm, 3.5);
  EXPECT_EQ(cmd.last.power_W, 18.0);
  // the revolution that ended at tick k: 0.3 k wrapped past 2 pi * 4 -> k = ceil(8 pi / 0.3) = 84
  EXPECT_NEAR(cmd.last.angle_rad, std::fmod(0.3 * 84, 2.0 * M_PI), 1e-12);
}

TEST(CadenceLoop, BadConfigurationIsRejectedBeforeAnyStimulation) {
  Rig rig;
  CadenceLoop loop({rig.stim, rig.erg}, rig.clock, rig.pattern, rig.options);
  CountingCommand cmd(100.0);
  const StepSchedule ref(50.0), res(1.0);
  TrialProgram test{cmd, ref, res, 1.0};
  SafetySupervisor sup{SafetyLimits{}};
  const std::vector<double> too_high = {80.0, 200.0};
  EXPECT_THROW(loop.run(test, sup, config_2ch(), too_high, nullptr), std::invalid_argument);
  devices::ChannelListConfig wrong_rate = config_2ch();
  wrong_rate.main_period_ms = 40.0;
  const std::vector<double> ok = {80.0, 80.0};
  EXPECT_THROW(loop.run(test, sup, wrong_rate, ok, nullptr), std::invalid_argument);
  EXPECT_EQ(rig.stim.starts, 0);
  EXPECT_THROW(CadenceLoop({rig.stim, rig.erg}, rig.clock, rig.pattern, LoopOptions{0.05, 0, 2, nullptr}),
               std::invalid_argument);
}

TEST(CadenceLoop, ATickAllocatesNothing) {
  Rig rig;
  CadenceLoop loop({rig.stim, rig.erg}, rig.clock, rig.pattern, rig.options);
  CountingCommand cmd(100.0);
  const StepSchedule ref(50.0, {{1.0, 60.0}}), res(1.0, {{0.5, 2.0}});
  TrialProgram test{cmd, ref, res, 100.0};
  SafetySupervisor sup{SafetyLimits{}};
  RecorderOptions ro;
  ro.csv_path = (fesctl::test::fresh_output_dir("loop_alloc") / "loop.csv").string();
  ro.capacity_rows = 1000;
  SignalRecorder rec(CadenceLoop::channel_names(2), ro);
  TimingStatistics timing;
  loop.begin(0.0, timing);
  ASSERT_TRUE(loop.tick(test, sup, &rec));
  fesctl::testing::AllocationCounter counter;
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(loop.tick(test, sup, &rec));
  EXPECT_EQ(counter.count(), 0u);
}

TEST(SequenceCommand, HoldsOneValuePerControllerPeriod) {
  SequenceCommand seq({10.0, 20.0, 30.0}, 0.05);
  CommandInputs in;
  in.t_s = 0.0;
  EXPECT_EQ(seq.pulse_width_us(in), 10.0);
  in.t_s = 0.05;
  EXPECT_EQ(seq.pulse_width_us(in), 20.0);
  in.t_s = 0.1;
  EXPECT_EQ(seq.pulse_width_us(in), 30.0);
  in.t_s = 7.0;
  EXPECT_EQ(seq.pulse_width_us(in), 30.0);
  EXPECT_THROW(SequenceCommand({}, 0.05), std::invalid_argument);
  ManualDialCommand dial(500.0);
  in.dial = 0.4;
  EXPECT_DOUBLE_EQ(dial.pulse_width_us(in), 200.0);
}

TEST(SteadyClock, SleepsUntilTheDeadline) {
  SteadyClock clock;
  const double target = clock.now_s() + 0.01;
  clock.sleep_until(target);
  EXPECT_GE(clock.now_s(), target);
  EXPECT_FALSE(clock.simulated());
  ManualClock manual;
  manual.sleep_until(2.0);
  manual.sleep_until(1.0);  // never goes back
  EXPECT_DOUBLE_EQ(manual.now_s(), 2.0);
}

}  // namespace
}  // namespace fesctl::runtime

#include "fesctl/runtime/stim_pattern_adapter.hpp"

namespace fesctl::runtime {
namespace {

TEST(StimPatternAdapter, PassesTheCrankStateToThePatternWithoutAllocating) {
  stim::PatternSettings ps;
  stim::ChannelSettings q;
  q.name = "right_quadriceps";
  q.channel = 1;
  q.start_rad = 55.0 * M_PI / 180.0;  // thesis Table 6.1
  q.stop_rad = 155.0 * M_PI / 180.0;
  q.current_mA = 90.0;
  q.latency_s = 0.0;
  ps.channels = {q};
  stim::StimulationPattern pattern(ps);
  StimPatternAdapter adapter(pattern);
  std::vector<devices::ChannelPulse> pulses(2);
  fesctl::testing::AllocationCounter counter;
  adapter.decide(100.0 * M_PI / 180.0, 0.0, 300.0, pulses);  // inside the interval
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_DOUBLE_EQ(pulses[0].pulse_width_us, 0.0);
  EXPECT_DOUBLE_EQ(pulses[1].pulse_width_us, 300.0);
  EXPECT_DOUBLE_EQ(pulses[1].current_mA, 90.0);
  adapter.decide(200.0 * M_PI / 180.0, 0.0, 300.0, pulses);  // outside
  EXPECT_DOUBLE_EQ(pulses[1].pulse_width_us, 0.0);
}

}  // namespace
}  // namespace fesctl::runtime

#include "fesctl/runtime/rst_command.hpp"

namespace fesctl::runtime {
namespace {

TEST(RstCommand, StepsTheControllerWithReferenceAndCadence) {
  // hand: R = 1, S = T = 2 -> u = 2 (r - y), saturated to [0, 100]
  design::RstPolynomials p;
  p.R = poly::Polynomial{1.0};
  p.S = poly::Polynomial{2.0};
  p.T = poly::Polynomial{2.0};
  p.A_aw = poly::Polynomial{1.0};
  p.u_min = 0.0;
  p.u_max = 100.0;
  p.Ts_s = 0.05;
  control::Rst rst(p);
  RstCommand cmd(rst);
  CommandInputs in;
  in.reference_rpm = 50.0;
  in.cadence_rpm = 45.0;
  fesctl::testing::AllocationCounter counter;
  EXPECT_DOUBLE_EQ(cmd.pulse_width_us(in), 10.0);
  in.cadence_rpm = 0.0;
  EXPECT_DOUBLE_EQ(cmd.pulse_width_us(in), 100.0);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace fesctl::runtime

namespace fesctl::runtime {
namespace {

/// A wall clock stand-in (simulated() == false) that wakes exactly on time except for one
/// deadline, where it wakes `late_s` after it: a machine that was busy once.
class OnceLateClock final : public Clock {
 public:
  OnceLateClock(double late_at_s, double late_s) : late_at_s_(late_at_s), late_s_(late_s) {}
  double now_s() const noexcept override { return t_s_; }
  void sleep_until(double t_s) noexcept override {
    if (t_s <= t_s_) return;
    t_s_ = std::abs(t_s - late_at_s_) < 1e-9 ? t_s + late_s_ : t_s;
  }
  bool simulated() const noexcept override { return false; }

 private:
  double t_s_ = 0.0;
  double late_at_s_;
  double late_s_;
};

// By hand: period 50 ms, the tick due at 0.15 s wakes 120 ms late (at 0.27 s). 120 / 50 =
// 2.4 whole periods: the ticks due at 0.15 and 0.20 s are skipped (2 missed), the loop
// carries on with the tick due at 0.25 s (20 ms late) and then 0.30, 0.35, ... on time. A
// replaying loop would instead run 0.15, 0.20, 0.25 back to back at 0.27 s.
TEST(CadenceLoop, ATickLateByWholePeriodsSkipsToTheNextBoundaryAndCountsTheMissedTicks) {
  Rig rig;
  rig.options.controller_every = 4;  // controller due at k = 0, 4, 8: k = 4 is skipped
  OnceLateClock clock(0.15, 0.12);
  CadenceLoop loop({rig.stim, rig.erg}, clock, rig.pattern, rig.options);
  CountingCommand cmd(200.0);
  const StepSchedule ref(50.0), res(1.0);
  TrialProgram test{cmd, ref, res, 0.5};
  SafetySupervisor sup{SafetyLimits{}};
  RecorderOptions ro;
  ro.csv_path = (fesctl::test::fresh_output_dir("loop_missed") / "loop.csv").string();
  ro.capacity_rows = 100;
  SignalRecorder rec(CadenceLoop::channel_names(2), ro);
  const std::vector<double> currents = {80.0, 80.0};
  const LoopResult r = loop.run(test, sup, config_2ch(), currents, &rec);
  EXPECT_TRUE(r.completed());
  EXPECT_EQ(r.timing.missed_ticks(), 2);
  EXPECT_EQ(r.ticks, 9);  // 11 boundaries 0 .. 0.5 s, 2 skipped
  const auto t = rec.column("t_s");
  ASSERT_EQ(t.size(), 9u);
  const double want[] = {0.0, 0.05, 0.10, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50};
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(t[i], want[i], 1e-9) << i;
  // The late tick's own lateness (120 ms) is what the statistics keep.
  EXPECT_NEAR(r.timing.lateness_s().max, 0.12, 1e-9);
  // Controller at k = 0, at k = 5 (the first tick past the skipped k = 4) and at k = 8.
  EXPECT_EQ(cmd.calls, 3);
}

}  // namespace
}  // namespace fesctl::runtime
