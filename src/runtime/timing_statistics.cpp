#include "fesctl/runtime/timing_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace fesctl::runtime {

void RunningStatistic::add(double x) noexcept {
  ++count;
  const double delta = x - mean;
  mean += delta / static_cast<double>(count);
  m2 += delta * (x - mean);
  max = count == 1 ? x : std::max(max, x);
}

double RunningStatistic::stddev() const noexcept {
  return count > 1 ? std::sqrt(m2 / static_cast<double>(count - 1)) : 0.0;
}

void TimingStatistics::add_tick(double lateness_s, double compute_s) noexcept {
  lateness_.add(lateness_s);
  compute_.add(compute_s);
  if (lateness_s + compute_s > period_s_) ++overruns_;
}

}  // namespace fesctl::runtime
