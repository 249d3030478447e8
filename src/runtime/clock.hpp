#pragma once
// Time sources for the runtime loop. The loop only asks "what time is it" and "wake me at
// t"; on hardware that is the monotonic steady_clock, in simulation the clock *is* the
// virtual world's integrator (simulation/simulated_clock.hpp advances the virtual
// cyclist to t), so the same loop code runs both, in real time or as fast as possible.
//
// Real-time contract: now_s() and sleep_until() allocate nothing and throw nothing.
#include <chrono>

namespace fesctl::runtime {

class Clock {
 public:
  virtual ~Clock() = default;
  /// Seconds since the clock's epoch (construction or reset).
  virtual double now_s() const noexcept = 0;
  /// Returns once now_s() >= t_s (immediately if already past).
  virtual void sleep_until(double t_s) noexcept = 0;
  /// True when time is simulated: wake-up lateness is then meaningless (always 0).
  virtual bool simulated() const noexcept = 0;
};

/// Wall time from std::chrono::steady_clock, epoch = construction.
class SteadyClock final : public Clock {
 public:
  SteadyClock();
  double now_s() const noexcept override;
  void sleep_until(double t_s) noexcept override;
  bool simulated() const noexcept override { return false; }

 private:
  std::chrono::steady_clock::time_point epoch_;
};

/// A clock that jumps to whatever time it is asked to sleep until; for tests and for
/// simulated devices that advance themselves.
class ManualClock : public Clock {
 public:
  double now_s() const noexcept override { return t_s_; }
  void sleep_until(double t_s) noexcept override {
    if (t_s > t_s_) t_s_ = t_s;
  }
  bool simulated() const noexcept override { return true; }

 private:
  double t_s_ = 0.0;
};

}  // namespace fesctl::runtime
