#pragma once
// A priority-inheritance mutex (PTHREAD_PRIO_INHERIT). The driver's port thread runs
// SCHED_FIFO; start(), diagnostics() and the mode query reach its state from ordinary
// threads (the loop's calls do not: they go through lock-free hand-offs). With a plain
// mutex an ordinary thread preempted while holding the lock stalls the port thread for as
// long as the scheduler ignores it (measured: 250+ ms on a loaded 2-core machine, longer
// than the watchdog period). With priority inheritance the holder is boosted until it
// unlocks. Satisfies Lockable (use with std::lock_guard / std::unique_lock and
// std::condition_variable_any). lock()/unlock() allocate nothing.
#include <pthread.h>

namespace fesctl::base {

class PiMutex {
 public:
  PiMutex() noexcept {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);
    pthread_mutex_init(&m_, &attr);
    pthread_mutexattr_destroy(&attr);
  }
  ~PiMutex() { pthread_mutex_destroy(&m_); }
  PiMutex(const PiMutex&) = delete;
  PiMutex& operator=(const PiMutex&) = delete;
  void lock() noexcept { pthread_mutex_lock(&m_); }
  bool try_lock() noexcept { return pthread_mutex_trylock(&m_) == 0; }
  void unlock() noexcept { pthread_mutex_unlock(&m_); }

 private:
  pthread_mutex_t m_;
};

}  // namespace fesctl::base
