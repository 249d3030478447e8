#pragma once
// A lock-free single-producer / single-consumer ring of T, preallocated at construction.
// One thread pushes, one other thread pops; neither ever waits for the other: a push into a
// full ring fails and is counted (dropped()), a pop from an empty ring fails. The real-time
// thread is always the side that must not wait: the loop pushes commands to a port thread
// and rows to the recorder thread, and never blocks on them.
//
// Indices grow without wrapping (64 bits: centuries at 1 MHz); slot = index mod capacity,
// capacity a power of two. The producer publishes a slot with a release store of tail_,
// the consumer frees it with a release store of head_ (Lamport's queue with C++11 atomics).
// try_push/try_pop allocate nothing, take no lock and throw nothing (T's copy assignment
// must not throw).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace fesctl::base {

template <typename T>
class SpscRing {
 public:
  /// Allocates room for at least `min_capacity` items (rounded up to a power of two);
  /// throws std::invalid_argument when min_capacity is 0 or absurdly large.
  explicit SpscRing(std::size_t min_capacity) {
    if (min_capacity == 0 || min_capacity > (std::size_t{1} << 30)) {
      throw std::invalid_argument("SpscRing: capacity must be in 1..2^30");
    }
    std::size_t c = 1;
    while (c < min_capacity) c <<= 1;
    slots_.resize(c);
    mask_ = c - 1;
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const noexcept { return slots_.size(); }

  /// Producer: false (and counted in dropped()) when the ring is full.
  bool try_push(const T& item) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= slots_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[static_cast<std::size_t>(tail) & mask_] = item;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Producer: true when a push would fail now (the consumer may free a slot at any time).
  bool full() const noexcept {
    return tail_.load(std::memory_order_relaxed) - head_.load(std::memory_order_acquire) >= slots_.size();
  }

  /// Consumer: false when the ring is empty.
  bool try_pop(T& out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    out = slots_[static_cast<std::size_t>(head) & mask_];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Items pushed / popped so far (either thread; a snapshot).
  std::uint64_t pushed() const noexcept { return tail_.load(std::memory_order_acquire); }
  std::uint64_t popped() const noexcept { return head_.load(std::memory_order_acquire); }
  /// Pushes refused because the ring was full.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  bool empty() const noexcept { return pushed() == popped(); }

 private:
  std::vector<T> slots_;
  std::size_t mask_ = 0;
  alignas(64) std::atomic<std::uint64_t> head_{0};  ///< next slot to pop (consumer)
  alignas(64) std::atomic<std::uint64_t> tail_{0};  ///< next slot to push (producer)
  alignas(64) std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace fesctl::base
