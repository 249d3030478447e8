#include "fesctl/runtime/wall_pacer.hpp"

#include <atomic>
#include <thread>

namespace fesctl::runtime {

namespace {
std::atomic<bool> g_wall_pacing{false};
}  // namespace

void WallPacer::wait_until(double t_s) noexcept {
  using clock = std::chrono::steady_clock;
  const auto now = clock::now();
  const auto since_zero = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(t_s));
  if (!anchored_ || now - (wall_at_zero_ + since_zero) > std::chrono::duration<double>(kRebase_s)) {
    wall_at_zero_ = now - since_zero;  // (re-)anchor: simulated t_s is now
    anchored_ = true;
    return;
  }
  std::this_thread::sleep_until(wall_at_zero_ + since_zero);
}

void set_wall_pacing(bool paced) noexcept { g_wall_pacing.store(paced); }
bool wall_pacing_requested() noexcept { return g_wall_pacing.load(); }

}  // namespace fesctl::runtime
