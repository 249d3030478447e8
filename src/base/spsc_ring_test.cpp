#include "fesctl/base/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

#include "allocation_counter.hpp"

namespace fesctl::base {
namespace {

TEST(SpscRing, CapacityIsRoundedUpToAPowerOfTwo) {
  EXPECT_EQ(SpscRing<int>(1).capacity(), 1u);
  EXPECT_EQ(SpscRing<int>(5).capacity(), 8u);
  EXPECT_EQ(SpscRing<int>(64).capacity(), 64u);
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
}

// By hand: a ring of 4 holds 4 items; the 5th and 6th pushes are refused and counted;
// items come out in the order they went in; after two pops two more fit.
TEST(SpscRing, FullRingRefusesAndCountsFifoOrderIsKept) {
  SpscRing<int> ring(4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FALSE(ring.full());
    EXPECT_TRUE(ring.try_push(i));
  }
  EXPECT_TRUE(ring.full());
  EXPECT_EQ(ring.dropped(), 0u);  // asking is not a refusal
  EXPECT_FALSE(ring.try_push(4));
  EXPECT_FALSE(ring.try_push(5));
  EXPECT_EQ(ring.dropped(), 2u);
  int x = -1;
  EXPECT_TRUE(ring.try_pop(x));
  EXPECT_EQ(x, 0);
  EXPECT_FALSE(ring.full());
  EXPECT_TRUE(ring.try_pop(x));
  EXPECT_EQ(x, 1);
  EXPECT_TRUE(ring.try_push(6));
  EXPECT_TRUE(ring.try_push(7));
  EXPECT_FALSE(ring.try_push(8));
  for (int want : {2, 3, 6, 7}) {
    ASSERT_TRUE(ring.try_pop(x));
    EXPECT_EQ(x, want);
  }
  EXPECT_FALSE(ring.try_pop(x));
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ(ring.pushed(), 6u);
  EXPECT_EQ(ring.popped(), 6u);
  EXPECT_EQ(ring.dropped(), 3u);
}

TEST(SpscRing, PushAndPopAllocateNothing) {
  struct Row {
    double v[16];
  };
  SpscRing<Row> ring(8);
  Row r{};
  fesctl::testing::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    r.v[0] = i;
    ring.try_push(r);
    if (i % 3 == 0) ring.try_pop(r);
  }
  EXPECT_EQ(counter.count(), 0u);
}

// Two threads: every item the producer got in arrives once, in order, and every refused
// push is counted, so accepted + dropped == attempts (a property, whatever the timing).
TEST(SpscRing, TwoThreadsDeliverInOrderAndCountEveryRefusal) {
  constexpr std::uint64_t kAttempts = 200000;
  SpscRing<std::uint64_t> ring(64);
  std::uint64_t accepted = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kAttempts; ++i) {
      if (ring.try_push(i)) ++accepted;
    }
  });
  std::uint64_t received = 0;
  std::uint64_t last = 0;
  bool ordered = true;
  bool first = true;
  for (;;) {
    std::uint64_t x = 0;
    if (ring.try_pop(x)) {
      ordered = ordered && (first || x > last);
      first = false;
      last = x;
      ++received;
      continue;
    }
    if (ring.pushed() + ring.dropped() == kAttempts && ring.empty()) break;
    std::this_thread::yield();
  }
  producer.join();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(received, accepted);
  EXPECT_EQ(accepted + ring.dropped(), kAttempts);
}

}  // namespace
}  // namespace fesctl::base
