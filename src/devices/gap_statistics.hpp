#pragma once
// Running statistics of the gaps between events (packets sent or received), in ms.
// add() allocates nothing; used to prove the watchdog schedule under load.
#include <algorithm>
#include <cstdint>
#include <limits>

namespace fesctl::devices {

struct GapStatistics {
  std::uint64_t count = 0;
  double min_ms = std::numeric_limits<double>::infinity();
  double max_ms = 0.0;
  double sum_ms = 0.0;
  double sum_sq_ms2 = 0.0;
  /// Gaps longer than `limit_ms` (set by the owner).
  double limit_ms = std::numeric_limits<double>::infinity();
  std::uint64_t over_limit = 0;

  void add(double gap_ms) noexcept {
    ++count;
    min_ms = std::min(min_ms, gap_ms);
    max_ms = std::max(max_ms, gap_ms);
    sum_ms += gap_ms;
    sum_sq_ms2 += gap_ms * gap_ms;
    if (gap_ms > limit_ms) ++over_limit;
  }
  double mean_ms() const noexcept { return count ? sum_ms / static_cast<double>(count) : 0.0; }
};

}  // namespace fesctl::devices
