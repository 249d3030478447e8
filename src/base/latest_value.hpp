#pragma once
// The latest value of T handed from one writer thread to one reader thread without either
// waiting: a triple buffer. The writer fills its private back buffer and swaps it with the
// middle one in one atomic exchange; the reader, when the middle one is fresh, swaps it
// with its private front buffer. Each side always owns one buffer outright, so a write never
// waits for a read and a read never retries (unlike a seqlock, whose reader loops while a
// write is under way, and whose racy payload copy a race detector rightly reports).
//
// Used for "newest sample / status in": a port thread publishes the crank sample and the
// stimulator status, the loop reads the newest one each tick. Intermediate values may be
// skipped (that is the point); read() returns the newest published value, or the initial
// value before the first write(). write()/read() allocate nothing, take no lock and throw
// nothing (T's copy assignment must not throw). One writer thread and one reader thread at
// a time; a mutex held around write() (or read()) lets several threads take turns.
#include <array>
#include <atomic>
#include <cstdint>

namespace fesctl::base {

template <typename T>
class LatestValue {
 public:
  explicit LatestValue(const T& initial = T{}) : buffers_{initial, initial, initial} {}
  LatestValue(const LatestValue&) = delete;
  LatestValue& operator=(const LatestValue&) = delete;

  /// Writer: publishes `value` as the newest.
  void write(const T& value) noexcept {
    buffers_[back_] = value;
    const std::uint8_t old =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
    writes_.fetch_add(1, std::memory_order_relaxed);
  }

  /// Reader: the newest published value.
  const T& read() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = old & kIndex;
    }
    return buffers_[front_];
  }

  /// Number of write() calls so far (either thread; a snapshot).
  std::uint64_t writes() const noexcept { return writes_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;  ///< middle holds a value the reader has not taken
  std::array<T, 3> buffers_;
  alignas(64) std::uint8_t back_ = 0;  ///< writer's
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t front_ = 2;  ///< reader's
  std::atomic<std::uint64_t> writes_{0};
};

}  // namespace fesctl::base
