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

}  // namespace fesctl::base
