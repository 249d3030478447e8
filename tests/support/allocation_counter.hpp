#pragma once
// Counts heap allocations while a guard is alive. Linked into every test program:
// real-time paths prove "allocates nothing" with
//
//   fesctl::testing::AllocationCounter counter;
//   controller.step(r, y);
//   EXPECT_EQ(counter.count(), 0);
//
// What is counted: every call of malloc, calloc, realloc, reallocarray, posix_memalign,
// aligned_alloc, memalign, valloc, pvalloc and (through them) every operator new overload,
// on every thread of the process. Eigen allocates through malloc, so a heap temporary in an
// Eigen expression shows. The test program defines these functions and forwards them to
// glibc's own allocator (__libc_malloc, ...), which glibc documents as the way to replace
// malloc; no hooks.
//
// Under AddressSanitizer (and ThreadSanitizer) the sanitizer owns malloc, and a second
// definition would conflict with its interceptors: there only the operator new overloads are
// counted (on every thread). counts_malloc() says which mode is built; a test that needs a
// bare malloc to show skips itself with GTEST_SKIP when it is false.
#include <sys/types.h>

#include <cstddef>

namespace fesctl::testing {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations made on any thread of the process since construction.
  std::size_t count() const;
  /// Allocations made on the constructing thread since construction (use where other threads
  /// of the test, e.g. an emulated device, allocate by design; say so in the test).
  std::size_t count_this_thread() const;

  /// True when malloc and friends are counted; false in a sanitizer build (operator new only).
  static bool counts_malloc() noexcept;
  /// Allocations the thread with kernel id `tid` has made since the process started (0 for a
  /// thread that never allocated). Diff two readings to count one thread over an interval.
  static std::size_t allocations_of_thread(pid_t tid) noexcept;
  /// Kernel id of the calling thread.
  static pid_t current_thread_id() noexcept;

 private:
  std::size_t start_all_;
  std::size_t start_this_;
};

}  // namespace fesctl::testing
