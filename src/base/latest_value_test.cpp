#include "fesctl/base/latest_value.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "allocation_counter.hpp"

namespace fesctl::base {
namespace {

TEST(LatestValue, ReadsTheInitialValueThenTheNewestWrite) {
  LatestValue<int> v(7);
  EXPECT_EQ(v.read(), 7);
  EXPECT_EQ(v.read(), 7);
  v.write(1);
  v.write(2);
  v.write(3);  // 1 and 2 are overwritten before any read: only the newest is seen
  EXPECT_EQ(v.read(), 3);
  EXPECT_EQ(v.read(), 3);  // reading again without a write keeps the value
  v.write(4);
  EXPECT_EQ(v.read(), 4);
  EXPECT_EQ(v.writes(), 4u);
}

TEST(LatestValue, WriteAndReadAllocateNothing) {
  struct Sample {
    double angle_rad, cadence_rpm;
    char detail[96];
  };
  LatestValue<Sample> v;
  Sample s{};
  fesctl::testing::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    s.angle_rad = i;
    v.write(s);
    if (i % 2 == 0) s = v.read();
  }
  EXPECT_EQ(counter.count(), 0u);
}

// Two threads: the writer publishes records whose fields all carry the same counter; a
// torn read (fields from two writes) would show different counters. The values read never
// go backwards, and the last one read after the writer is done is its last write.
TEST(LatestValue, TwoThreadsReadWholeRecordsThatNeverGoBackwards) {
  struct Record {
    std::uint64_t a = 0, b = 0, c = 0, d = 0;
  };
  constexpr std::uint64_t kWrites = 200000;
  LatestValue<Record> v;
  std::atomic<bool> done{false};
  std::atomic<bool> reading{false};
  std::thread writer([&] {
    while (!reading.load()) std::this_thread::yield();  // overlap the two threads
    for (std::uint64_t i = 1; i <= kWrites; ++i) v.write(Record{i, i, i, i});
    done = true;
  });
  std::uint64_t last = 0;
  bool whole = true;
  bool monotonic = true;
  std::uint64_t reads = 0;
  reading = true;
  do {
    const Record r = v.read();
    whole = whole && r.a == r.b && r.b == r.c && r.c == r.d;
    monotonic = monotonic && r.a >= last;
    last = r.a;
    ++reads;
  } while (!done.load());
  writer.join();
  EXPECT_TRUE(whole);
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(v.read().a, kWrites);
  EXPECT_GT(reads, 0u);
}

}  // namespace
}  // namespace fesctl::base
