#pragma once
// The multi-rate runtime loop of isotonic FES cycling (seed 000 Bild 3 and 8, thesis
// Fig. 4.10). One tick per stimulation period T_stim (20 Hz -> 50 ms, seed 000 §2.3):
//
//   1. sleep until the tick's deadline t0 + k T_stim (wall clock, or the simulated world
//      advancing the virtual cyclist under the pulses sent last tick);
//   2. sense: read the crank sample;
//   3. supervise (every tick): sample staleness/NaN/cadence range, device faults,
//      operator stop;
//   4. the controller, at one of two kinds of rates: every controller_every-th tick (an
//      integer multiple of the base tick T_stim: 50 ms for cadence control on the
//      trike, 5 ms base ticks on an ergometer), or once per crank revolution (an event,
//      e.g. the work-rate controller of thesis §6.4; and at the first tick): w from the
//      intensity command with the reference and the crank sample; the supervisor limits
//      it and the command learns the applied value (anti-windup);
//   5. pattern decision at the stimulation rate: per-channel pulses from crank angle,
//      cadence and w; the supervisor's final limits; update() -- or stop() once latched;
//   6. the trainer resistance from the test's schedule;
//   7. record one row (handed to the recorder's own thread; the loop never writes a file);
//      time the tick's work (steady_clock) and its wake-up lateness.
//
// Missed ticks: a tick that wakes a whole period or more after its deadline (the machine
// was busy) does not replay the ticks it missed back to back, which would send a burst of
// stale pattern decisions to the stimulator: it skips to the latest tick boundary that has
// passed, counts the skipped ticks (TimingStatistics::missed_ticks, in every session
// summary's timing) and carries on from there. Rows of skipped ticks are absent from the
// log (their times are missing from t_s); the controller runs at the first tick at or past
// each of its periods. With a simulated clock nothing is ever late.
//
// Real-time priority: run() raises its thread to SCHED_FIFO at LoopOptions::realtime_priority
// for the test where the kernel allows it (LoopResult::realtime says whether it did; the
// sessions log it) and restores the thread's previous scheduling afterwards.
//
// The loop cannot tell a simulated device from hardware. Real-time contract: tick()
// allocates nothing and throws nothing (tested with an allocation counter).
#include <atomic>
#include <string>
#include <vector>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/runtime/clock.hpp"
#include "fesctl/runtime/loop_interfaces.hpp"
#include "fesctl/runtime/safety_supervisor.hpp"
#include "fesctl/runtime/signal_recorder.hpp"
#include "fesctl/runtime/step_schedule.hpp"
#include "fesctl/runtime/timing_statistics.hpp"

namespace fesctl::runtime {

/// When the loop calls the intensity command.
enum class ControllerTrigger {
  every_n_ticks,   ///< every controller_every-th base tick
  each_revolution  ///< at the first tick and at every tick where the crank completed a revolution
};

struct LoopOptions {
  double stim_period_s = 0.05;  ///< the base tick: sensing and pattern decisions (20 Hz)
  int controller_every = 1;     ///< controller period = controller_every * stim_period_s
  int channel_count = 6;        ///< channels driven (QL, QR, HL, HR, GL, GR)
  /// Optional operator stop flag owned by the caller (e.g. set by a SIGINT handler);
  /// checked every tick like request_operator_stop().
  const std::atomic<bool>* stop_flag = nullptr;
  ControllerTrigger controller_trigger = ControllerTrigger::every_n_ticks;
  /// SCHED_FIFO priority of the loop thread during run() (0: normal scheduling); below the
  /// port threads' 40, which keep the devices' watchdogs.
  int realtime_priority = 30;
  void validate() const;        ///< throws std::invalid_argument naming the field
};

struct LoopDevices {
  devices::Stimulator& stimulator;
  devices::Ergometer& ergometer;
  const devices::IntensityDial* dial = nullptr;
};

/// One trial: what drives w, the reference and resistance schedules, its duration.
struct TrialProgram {
  IntensityCommand& command;
  const StepSchedule& reference_rpm;
  const StepSchedule& resistance;
  double duration_s = 0.0;
};

struct LoopResult {
  std::int64_t ticks = 0;
  double duration_s = 0.0;              ///< time the loop ran (until the end or a stop)
  StopReason stop_reason = StopReason::none;  ///< first (latching) reason
  double stop_time_s = 0.0;
  std::vector<StopEvent> stop_events;   ///< every reason the supervisor saw
  long clamp_count = 0;
  TimingStatistics timing;
  bool realtime = false;  ///< the loop thread ran at SCHED_FIFO (see LoopOptions::realtime_priority)
  bool completed() const { return stop_reason == StopReason::end_of_test; }
};

class CadenceLoop {
 public:
  /// Validates options; allocates the pulse buffer and the record row.
  CadenceLoop(LoopDevices devices, Clock& clock, PulsePattern& pattern, LoopOptions options);

  /// Recorder channel names of a loop with n channels, in row order.
  static std::vector<std::string> channel_names(int channel_count);

  /// Runs one test from the clock's current time: checks the configuration with the
  /// supervisor (throws std::invalid_argument before any stimulation), starts the
  /// stimulator, ticks until the duration has elapsed or the supervisor stops, stops the
  /// stimulator. Every tick is recorded when recorder != nullptr.
  LoopResult run(TrialProgram& test, SafetySupervisor& supervisor,
                 const devices::ChannelListConfig& config, std::span<const double> currents_mA,
                 SignalRecorder* recorder);

  /// Operator stop from any thread (or a signal handler): latched at the next tick.
  void request_operator_stop() noexcept { operator_stop_.store(true); }

  /// Prepares the tick state for a test starting at t0_s (used by run(); public so that a
  /// test can step ticks one by one).
  void begin(double t0_s, TimingStatistics& timing) noexcept;
  /// One stimulation period; false once the supervisor has stopped or the test is over.
  bool tick(TrialProgram& test, SafetySupervisor& supervisor, SignalRecorder* recorder) noexcept;

 private:
  LoopDevices devices_;
  Clock& clock_;
  PulsePattern& pattern_;
  LoopOptions options_;
  std::vector<devices::ChannelPulse> pulses_;
  std::vector<double> row_;
  std::atomic<bool> operator_stop_{false};
  TimingStatistics* timing_ = nullptr;
  double t0_s_ = 0.0;
  std::int64_t k_ = 0;
  std::int64_t next_controller_k_ = 0;
  double w_us_ = 0.0;
  double last_angle_rad_ = 0.0;
  long revolutions_ = 0;
  double last_resistance_ = 0.0;
  bool resistance_set_ = false;
};

}  // namespace fesctl::runtime
