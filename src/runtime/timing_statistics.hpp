#pragma once
// Measured timing of the loop: how late each tick woke up relative to its deadline (only
// meaningful on a wall clock) and how long the tick's work took (always measured with
// steady_clock), with mean, standard deviation (Welford), maximum, lateness percentiles
// (p50, p99 from a log-spaced histogram), the number of overruns (wake-up lateness plus
// work longer than the tick period) and the number of ticks missed and skipped (the
// missed-tick policy of CadenceLoop: a tick that wakes a whole period or more late skips to
// the next tick boundary instead of replaying the missed ticks back to back).
// Allocation-free.
#include <array>
#include <cstdint>

namespace fesctl::runtime {

struct RunningStatistic {
  std::int64_t count = 0;
  double mean = 0.0;
  double m2 = 0.0;  ///< sum of squared deviations (Welford)
  double max = 0.0;
  void add(double x) noexcept;
  double stddev() const noexcept;
};

/// Counts of non-negative values in log-spaced bins, 1 µs .. 100 s, kBinsPerDecade bins per
/// decade (a bin spans a factor 10^(1/50) = 1.047, so a percentile is known to within 4.7 %);
/// values below 1 µs fall in the first bin, above 100 s in the last.
class LogHistogram {
 public:
  static constexpr int kBinsPerDecade = 50;
  static constexpr double kLow_s = 1e-6;
  static constexpr int kDecades = 8;
  static constexpr int kBins = kBinsPerDecade * kDecades;
  void add(double x_s) noexcept;
  std::int64_t count() const noexcept { return count_; }
  /// The q-quantile (0 < q <= 1): the geometric centre of the bin holding the ceil(q n)-th
  /// smallest value; 0 when empty.
  double quantile(double q) const noexcept;

 private:
  std::array<std::int64_t, kBins> bins_{};
  std::int64_t count_ = 0;
};

class TimingStatistics {
 public:
  explicit TimingStatistics(double period_s = 0.05) : period_s_(period_s) {}
  void add_tick(double lateness_s, double compute_s) noexcept;
  /// Ticks the loop skipped (woke a whole period or more after their deadline).
  void add_missed(std::int64_t ticks) noexcept { missed_ticks_ += ticks; }
  const RunningStatistic& lateness_s() const noexcept { return lateness_; }
  const RunningStatistic& compute_s() const noexcept { return compute_; }
  const LogHistogram& lateness_histogram() const noexcept { return lateness_histogram_; }
  double lateness_p50_s() const noexcept { return lateness_histogram_.quantile(0.50); }
  double lateness_p99_s() const noexcept { return lateness_histogram_.quantile(0.99); }
  std::int64_t overruns() const noexcept { return overruns_; }
  std::int64_t missed_ticks() const noexcept { return missed_ticks_; }
  double period_s() const noexcept { return period_s_; }

 private:
  double period_s_;
  RunningStatistic lateness_;
  RunningStatistic compute_;
  LogHistogram lateness_histogram_;
  std::int64_t overruns_ = 0;
  std::int64_t missed_ticks_ = 0;
};

}  // namespace fesctl::runtime
