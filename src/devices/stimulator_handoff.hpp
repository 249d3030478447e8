#pragma once
// The lock-free hand-off between a stimulator driver's control (loop) thread and its port
// thread, shared by the RehaStim1 and RehaStim2 drivers. The loop side (update(), stop(),
// status()) takes no lock, allocates nothing and never waits: pulse lists go out through a
// 16-entry ring (a full ring drops the list and counts it), stop() and a limit violation
// through atomics, the status comes back through a latest-value buffer. The port side is
// called by the port thread only (and by start() while it holds the driver's lock).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>

#include "fesctl/base/latest_value.hpp"
#include "fesctl/base/spsc_ring.hpp"
#include "fesctl/devices/stimulator.hpp"

namespace fesctl::devices {

/// What a device accepts per pulse (checked on the loop side before a list is encoded).
struct PulseLimits {
  int max_current_mA = 0;
  int max_pulse_width_us = 0;
};

/// PulseList: the device's list message, with `count` and `channels[i]` in ascending
/// channel order (sm1::Update, sm2::StartChannelList).
template <typename PulseList>
class StimulatorHandoff {
 public:
  // --- loop side ---

  /// Checks the pulses of the active channels against `limits` and the mode set by
  /// start(), encodes each with `encode(list.channels[i], pulse)` and hands the list to the
  /// port thread. A pulse outside the limits hands nothing over and latches a
  /// limit_violation naming the channel and values (status() shows it at once). Returns
  /// whether the port thread should be woken (false: not running, nothing to do).
  template <typename EncodeChannel>
  bool update(std::span<const ChannelPulse> pulses, const PulseLimits& limits,
              EncodeChannel&& encode) noexcept {
    if (!status().running) return false;
    const auto active_mask = active_mask_.load(std::memory_order_relaxed);
    const int max_mode = max_mode_.load(std::memory_order_relaxed);
    PulseList next;
    std::size_t slot = 0;
    for (int ch = 0; ch < kMaxStimChannels; ++ch) {
      if ((active_mask & (1u << ch)) == 0) continue;
      ChannelPulse p{};
      if (static_cast<std::size_t>(ch) < pulses.size()) p = pulses[static_cast<std::size_t>(ch)];
      if (!(p.current_mA >= 0.0 && p.current_mA <= limits.max_current_mA) ||
          !(p.pulse_width_us >= 0.0 && p.pulse_width_us <= limits.max_pulse_width_us) ||
          static_cast<int>(p.mode) > max_mode) {
        std::snprintf(fault_detail_.data(), fault_detail_.size(),
                      "channel %d: %.1f mA / %.1f us / mode %d outside 0..%d mA, 0..%d us, mode <= %d",
                      ch + 1, p.current_mA, p.pulse_width_us, static_cast<int>(p.mode), limits.max_current_mA,
                      limits.max_pulse_width_us, max_mode);
        fault_.store(true, std::memory_order_release);  // status() shows it at once
        return true;
      }
      encode(next.channels[slot], p);
      ++slot;
    }
    next.count = static_cast<std::uint8_t>(slot);
    pulses_.try_push(next);  // full: counted (dropped()), never waited on
    return true;
  }

  /// Stops at once as far as status() is concerned; the port thread sees it via take_stop().
  void stop() noexcept {
    stopped_.store(true, std::memory_order_relaxed);
    stop_serial_.fetch_add(1, std::memory_order_release);
  }

  /// The port thread's last status plus what the loop itself did since: a limit violation
  /// latches at once, a stop() stops at once.
  StimulatorStatus status() const noexcept {
    StimulatorStatus s = status_.read();
    if (fault_.load(std::memory_order_acquire)) {
      s.running = false;
      if (s.fault == StimulatorFault::none) {
        s.fault = StimulatorFault::limit_violation;
        s.fault_detail = fault_detail_;
      }
    }
    if (stopped_.load(std::memory_order_relaxed)) s.running = false;
    return s;
  }

  // --- port side ---

  /// start(): forget the loop's stop and limit violation of the last run.
  void rearm() noexcept {
    fault_.store(false, std::memory_order_relaxed);
    fault_taken_ = false;
    stopped_.store(false, std::memory_order_relaxed);
  }
  /// start(): the channels and the highest pulse mode update() accepts.
  void set_channels(std::uint8_t active_mask, int max_mode) noexcept {
    active_mask_.store(active_mask, std::memory_order_relaxed);
    max_mode_.store(max_mode, std::memory_order_relaxed);
  }
  /// The detail of a limit violation the loop latched, once per violation; nullptr if none.
  const char* take_fault() noexcept {
    if (!fault_.load(std::memory_order_acquire) || fault_taken_) return nullptr;
    fault_taken_ = true;
    return fault_detail_.data();
  }
  /// Whether stop() was called since the last take_stop().
  bool take_stop() noexcept {
    const std::uint64_t stops = stop_serial_.load(std::memory_order_acquire);
    if (stops == stop_serial_seen_) return false;
    stop_serial_seen_ = stops;
    return true;
  }
  /// The oldest list handed over and not yet taken.
  bool pop(PulseList& out) noexcept { return pulses_.try_pop(out); }
  void publish(const StimulatorStatus& s) noexcept { status_.write(s); }
  /// Lists refused because the ring was full.
  std::uint64_t dropped() const noexcept { return pulses_.dropped(); }

 private:
  // loop -> port
  base::SpscRing<PulseList> pulses_{16};
  std::atomic<std::uint64_t> stop_serial_{0};  ///< stop() calls
  std::atomic<bool> stopped_{false};           ///< stop() since the last rearm()
  /// update() found pulses outside the limits (latched until rearm()); the detail is
  /// written before the flag is set and read after it.
  std::atomic<bool> fault_{false};
  std::array<char, 128> fault_detail_{};
  // set by start()
  std::atomic<std::uint8_t> active_mask_{0};
  std::atomic<int> max_mode_{0};
  // port -> loop
  mutable base::LatestValue<StimulatorStatus> status_;
  // the port thread's own
  std::uint64_t stop_serial_seen_ = 0;
  bool fault_taken_ = false;
};

}  // namespace fesctl::devices
