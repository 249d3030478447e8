#pragma once
// The safety supervisor: runs every loop tick, before anything reaches the stimulator.
//
//  * Limits (clamp, counted): pulse widths are clamped to [0, max_pulse_width_us]; the
//    controller saturating at the limit is normal operation, not a fault.
//  * Stops (latched): a stale crank sensor, NaN/Inf in a sample or in the command, a
//    cadence out of [min, max] (the lower bound is armed once the crank has been inside
//    the range, so start-up from rest is possible; overspeed is checked from the start),
//    a crank torque beyond the spasm limit, a channel current above the limit, a stimulator or ergometer
//    fault, an operator stop. Once stopped, every later pulse is forced to zero until a new supervisor is
//    built: restarting after a fault is a deliberate act of the operator, not of the loop.
//  * Every reason seen is recorded once (time, reason, offending value), not just the
//    first, so a report can say "stale sensor at 12.3 s, then stimulator link lost".
//  * Frequency and current limits of the channel-list configuration are checked before
//    stimulation starts (check_configuration throws, naming the field and value).
//
// Real-time contract: everything except the constructor and check_configuration allocates
// nothing and throws nothing.
#include <array>
#include <span>
#include <string_view>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/runtime/stop_reason.hpp"

namespace fesctl::runtime {

struct SafetyLimits {
  double max_pulse_width_us = 500.0;  ///< seed 000 §2.1 used 0-800 us; 500 us is safer
  double max_current_mA = 120.0;      ///< seed 000 §2.1: "bis zu 120 mA"
  double min_frequency_Hz = 10.0;     ///< below ~10 Hz contractions do not fuse
  double max_frequency_Hz = 50.0;     ///< above ~50 Hz fatigue is needlessly fast
  double stale_timeout_s = 0.25;      ///< 5 stimulation periods at 20 Hz without a sample
  double min_cadence_rpm = 5.0;       ///< slower than this counts as a stalled crank
  double max_cadence_rpm = 100.0;     ///< overspeed
  /// |crank torque| beyond this is a spasm (the stimulated legs of S1 stay below 10 N m,
  /// docs/runtime.md): stimulation stops at once.
  double max_torque_Nm = 40.0;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

struct StopEvent {
  double t_s = 0.0;
  StopReason reason = StopReason::none;
  double value = 0.0;  ///< the offending value (cadence, current, age of sample, ...)
  /// What the device said (a stimulator fault's detail), NUL-terminated; empty otherwise.
  std::array<char, 128> detail_text{};
  std::string_view detail() const noexcept { return std::string_view(detail_text.data()); }
};

class SafetySupervisor {
 public:
  static constexpr int kMaxEvents = 16;

  /// Validates the limits (throws std::invalid_argument).
  explicit SafetySupervisor(const SafetyLimits& limits);

  /// Before stimulation: stimulation frequency 1000/main_period_ms within
  /// [min_frequency_Hz, max_frequency_Hz], every active channel's current within
  /// [0, max_current_mA]. Throws std::invalid_argument naming the channel and value.
  void check_configuration(const devices::ChannelListConfig& config,
                           std::span<const double> currents_mA) const;

  /// Sensor checks of one tick (staleness, NaN, cadence range, spasm torque).
  void check_sample(const devices::CrankSample& sample, double t_s) noexcept;
  /// Device checks of one tick.
  void check_devices(const devices::StimulatorStatus& stimulator, bool ergometer_faulted,
                     double t_s) noexcept;
  /// Operator stop, end of test, or any other externally decided stop.
  void request_stop(StopReason reason, double t_s, double value = 0.0) noexcept;

  /// The commanded (uniform) pulse width after limiting: NaN/Inf stops; otherwise clamped
  /// to [0, max_pulse_width_us]; 0 once stopped.
  double limit_command(double pulse_width_us, double t_s) noexcept;
  /// Final check of the pulses about to be sent: currents above the limit stop; pulse
  /// widths are clamped; everything is zeroed once stopped.
  void limit_pulses(std::span<devices::ChannelPulse> pulses, double t_s) noexcept;

  bool stopped() const noexcept { return stopped_; }
  /// The reason that latched the stop (none while running).
  StopReason stop_reason() const noexcept { return stop_reason_; }
  double stop_time_s() const noexcept { return stop_time_s_; }
  /// Every distinct reason seen, in order (at most kMaxEvents).
  std::span<const StopEvent> events() const noexcept {
    return {events_.data(), static_cast<std::size_t>(event_count_)};
  }
  /// How many pulse widths had to be clamped to the limit.
  long clamp_count() const noexcept { return clamp_count_; }
  const SafetyLimits& limits() const noexcept { return limits_; }

 private:
  void trip(StopReason reason, double t_s, double value, std::string_view detail = {}) noexcept;

  SafetyLimits limits_;
  bool stopped_ = false;
  StopReason stop_reason_ = StopReason::none;
  double stop_time_s_ = 0.0;
  std::array<StopEvent, kMaxEvents> events_{};
  int event_count_ = 0;
  long clamp_count_ = 0;
  bool have_sample_ = false;
  std::uint32_t last_sequence_ = 0;
  double last_fresh_t_s_ = 0.0;
  bool cadence_armed_ = false;
};

}  // namespace fesctl::runtime
