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

void LogHistogram::add(double x_s) noexcept {
  int bin = 0;
  if (x_s > kLow_s) {  // NaN and values <= 1 µs go to bin 0
    const double b = std::floor(std::log10(x_s / kLow_s) * kBinsPerDecade);
    bin = b >= kBins - 1 ? kBins - 1 : static_cast<int>(b);
  }
  ++bins_[static_cast<std::size_t>(bin)];
  ++count_;
}

double LogHistogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const auto rank =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(q * static_cast<double>(count_))));
  std::int64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= rank) return kLow_s * std::pow(10.0, (b + 0.5) / kBinsPerDecade);
  }
  return kLow_s * std::pow(10.0, static_cast<double>(kDecades));
}

void TimingStatistics::add_tick(double lateness_s, double compute_s) noexcept {
  lateness_.add(lateness_s);
  compute_.add(compute_s);
  lateness_histogram_.add(lateness_s);
  if (lateness_s + compute_s > period_s_) ++overruns_;
}

}  // namespace fesctl::runtime
