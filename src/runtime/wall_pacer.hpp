#pragma once
// `--realtime`: a simulated session paced at wall-clock speed (for demonstrations and the
// live view). The simulated world's clock still integrates the virtual cyclist; after it
// has advanced to t, WallPacer sleeps until the wall clock has caught up with t.
//
// Simulated time does not move while a session identifies or designs between trials, but
// the wall clock does: when the wall clock is ahead of the simulation by more than
// kRebase_s the pacer re-anchors instead of running the next trial fast to catch up.
//
// The request is process-wide (set_wall_pacing, by the command line before the session
// builds its devices), so every simulated clock built afterwards is paced.
//
// Real-time contract: wait_until() allocates nothing and throws nothing.
#include <chrono>

namespace fesctl::runtime {

class WallPacer {
 public:
  static constexpr double kRebase_s = 0.25;
  /// Returns once the wall clock has reached simulated time t_s (anchored at the first call).
  void wait_until(double t_s) noexcept;

 private:
  bool anchored_ = false;
  std::chrono::steady_clock::time_point wall_at_zero_{};
};

void set_wall_pacing(bool paced) noexcept;
bool wall_pacing_requested() noexcept;

}  // namespace fesctl::runtime
