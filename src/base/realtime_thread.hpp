#pragma once
// Raises the calling thread to SCHED_FIFO at `priority` (1..99) so that a port thread keeps
// its watchdog schedule on a loaded machine. Needs CAP_SYS_NICE or an rtprio limit
// (/etc/security/limits.conf: "@dialout - rtprio 50"); returns false, changing nothing,
// when not permitted. priority <= 0 does nothing and returns false.
namespace fesctl::base {

bool make_current_thread_realtime(int priority) noexcept;

/// SCHED_FIFO at `priority` for the calling thread while the object lives (the runtime loop
/// during a test), then the thread's previous policy and priority again, so that the
/// analysis after a test does not run at real-time priority. active() says whether the
/// kernel allowed it.
class ScopedRealtime {
 public:
  explicit ScopedRealtime(int priority) noexcept;
  ~ScopedRealtime();
  ScopedRealtime(const ScopedRealtime&) = delete;
  ScopedRealtime& operator=(const ScopedRealtime&) = delete;
  bool active() const noexcept { return active_; }

 private:
  bool active_ = false;
  int old_policy_ = 0;
  int old_priority_ = 0;
};

}  // namespace fesctl::base
