#include "fesctl/runtime/operator_stop.hpp"

namespace fesctl::runtime {

namespace {
std::atomic<const std::atomic<bool>*> g_installed_flag{nullptr};
static_assert(std::atomic<const std::atomic<bool>*>::is_always_lock_free);
}  // namespace

void install_operator_stop(const std::atomic<bool>* flag) noexcept {
  g_installed_flag.store(flag, std::memory_order_release);
}

bool operator_stop_requested() noexcept {
  const std::atomic<bool>* flag = g_installed_flag.load(std::memory_order_acquire);
  return flag != nullptr && flag->load(std::memory_order_relaxed);
}

}  // namespace fesctl::runtime
