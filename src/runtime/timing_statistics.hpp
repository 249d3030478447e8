#pragma once
// Measured timing of the loop: how late each tick woke up relative to its deadline (only
// meaningful on a wall clock) and how long the tick's work took (always measured with
// steady_clock), with mean, standard deviation (Welford), maximum and the number of
// overruns (work longer than the tick period). Allocation-free.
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

class TimingStatistics {
 public:
  explicit TimingStatistics(double period_s = 0.05) : period_s_(period_s) {}
  void add_tick(double lateness_s, double compute_s) noexcept;
  const RunningStatistic& lateness_s() const noexcept { return lateness_; }
  const RunningStatistic& compute_s() const noexcept { return compute_; }
  std::int64_t overruns() const noexcept { return overruns_; }
  double period_s() const noexcept { return period_s_; }

 private:
  double period_s_;
  RunningStatistic lateness_;
  RunningStatistic compute_;
  std::int64_t overruns_ = 0;
};

}  // namespace fesctl::runtime
