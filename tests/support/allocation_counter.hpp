#pragma once
// Counts heap allocations made through the global operator new while a guard is alive.
// Linked into every test program: real-time paths prove "allocates nothing" with
//
//   fesctl::testing::AllocationCounter counter;
//   controller.step(r, y);
//   EXPECT_EQ(counter.count(), 0);
#include <cstddef>

namespace fesctl::testing {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations made on this thread since construction.
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace fesctl::testing
