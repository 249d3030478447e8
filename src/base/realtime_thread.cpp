#include "fesctl/base/realtime_thread.hpp"

#include <pthread.h>
#include <sched.h>

namespace fesctl::base {

bool make_current_thread_realtime(int priority) noexcept {
  if (priority <= 0) return false;
  const int max = sched_get_priority_max(SCHED_FIFO);
  sched_param p{};
  p.sched_priority = priority > max ? max : priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
}

ScopedRealtime::ScopedRealtime(int priority) noexcept {
  sched_param old{};
  if (pthread_getschedparam(pthread_self(), &old_policy_, &old) != 0) return;
  old_priority_ = old.sched_priority;
  active_ = make_current_thread_realtime(priority);
}

ScopedRealtime::~ScopedRealtime() {
  if (!active_) return;
  sched_param old{};
  old.sched_priority = old_priority_;
  pthread_setschedparam(pthread_self(), old_policy_, &old);
}

}  // namespace fesctl::base
