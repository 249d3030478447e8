// The allocation guard counts what the real-time tests rely on it to count: a test that
// passes "allocates nothing" is only as good as the guard's ability to see an allocation.
// Every expected count below is the number of allocation calls the test body makes by
// construction (one per call), independent of the guard's implementation.
#include <gtest/gtest.h>

#include <malloc.h>

#include <Eigen/Dense>
#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>

#include "allocation_counter.hpp"

namespace fesctl::testing {
namespace {

// Storing each result in a volatile sink keeps the optimiser from eliding a malloc/free pair.
void* volatile g_sink = nullptr;

#define SKIP_WITHOUT_MALLOC_COUNTING()                                                         \
  if (!AllocationCounter::counts_malloc())                                                     \
  GTEST_SKIP() << "sanitizer build: the sanitizer owns malloc, so only operator new is counted " \
                  "(tests/support/allocation_counter.hpp)"

TEST(AllocationCounter, StackWorkCountsNothing) {
  AllocationCounter counter;
  double a[16] = {};
  for (int i = 0; i < 16; ++i) a[i] = i * 0.5;
  Eigen::Matrix<double, 4, 4> m = Eigen::Map<Eigen::Matrix<double, 4, 4>>(a);
  const double s = (m * m).sum();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(s, 0.0);
}

TEST(AllocationCounter, SeesARawMalloc) {
  SKIP_WITHOUT_MALLOC_COUNTING();
  AllocationCounter counter;
  g_sink = std::malloc(64);
  std::free(g_sink);
  EXPECT_EQ(counter.count(), 1u);
  EXPECT_EQ(counter.count_this_thread(), 1u);
}

TEST(AllocationCounter, SeesEveryCAllocator) {
  SKIP_WITHOUT_MALLOC_COUNTING();
  AllocationCounter counter;
  g_sink = std::calloc(4, 16);
  g_sink = std::realloc(g_sink, 256);
  std::free(g_sink);
  void* p = nullptr;
  ASSERT_EQ(posix_memalign(&p, 64, 128), 0);
  g_sink = p;
  std::free(g_sink);
  g_sink = std::aligned_alloc(64, 128);
  std::free(g_sink);
  g_sink = memalign(64, 100);
  std::free(g_sink);
  g_sink = valloc(100);
  std::free(g_sink);
  EXPECT_EQ(counter.count(), 6u);
}

TEST(AllocationCounter, SeesAKnownEigenHeapAllocation) {
  SKIP_WITHOUT_MALLOC_COUNTING();  // Eigen allocates through malloc, not operator new
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(8, 8);
  AllocationCounter counter;
  const Eigen::MatrixXd b = a * a;  // a dynamic-size product allocates its result
  EXPECT_GE(counter.count(), 1u);
  EXPECT_EQ(b(3, 3), 1.0);
}

struct alignas(64) Overaligned {
  double v[8];
};

TEST(AllocationCounter, SeesEveryOperatorNewOverload) {
  AllocationCounter counter;
  g_sink = new int(3);
  delete static_cast<int*>(g_sink);
  g_sink = new int[4];
  delete[] static_cast<int*>(g_sink);
  g_sink = new (std::nothrow) int(4);
  delete static_cast<int*>(g_sink);
  g_sink = new (std::nothrow) int[4];
  delete[] static_cast<int*>(g_sink);
  g_sink = new Overaligned;
  delete static_cast<Overaligned*>(g_sink);
  g_sink = new Overaligned[2];
  delete[] static_cast<Overaligned*>(g_sink);
  EXPECT_EQ(counter.count(), 6u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(g_sink) % 64, 0u);
}

TEST(AllocationCounter, SeesAMallocOnAnotherThread) {
  SKIP_WITHOUT_MALLOC_COUNTING();
  std::atomic<int> stage{0};
  std::atomic<pid_t> worker_tid{0};
  std::thread worker([&] {
    worker_tid = AllocationCounter::current_thread_id();
    stage = 1;
    while (stage.load() != 2) std::this_thread::yield();
    for (int i = 0; i < 3; ++i) {
      g_sink = std::malloc(32);
      std::free(g_sink);
    }
    stage = 3;
  });
  while (stage.load() != 1) std::this_thread::yield();
  const std::size_t worker_before = AllocationCounter::allocations_of_thread(worker_tid);
  AllocationCounter counter;
  stage = 2;
  while (stage.load() != 3) std::this_thread::yield();
  EXPECT_GE(counter.count(), 3u);
  EXPECT_EQ(counter.count_this_thread(), 0u);
  EXPECT_EQ(AllocationCounter::allocations_of_thread(worker_tid) - worker_before, 3u);
  worker.join();
}

}  // namespace
}  // namespace fesctl::testing
