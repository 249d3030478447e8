#include "fesctl/sessions/latency_sweep/latency_choice.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/model/signal_metrics.hpp"

namespace fesctl::sessions {

nlohmann::json LatencyPoint::to_json() const {
  return {{"latency_ms", latency_ms},
          {"completed", completed},
          {"stop_reason", stop_reason},
          {"mean_cadence_rpm", mean_cadence_rpm},
          {"ripple_rpm", ripple_rpm},
          {"first_harmonic_rpm", first_harmonic_rpm},
          {"second_harmonic_rpm", second_harmonic_rpm}};
}

void evaluate_steady_cadence(std::span<const double> t_s, std::span<const double> angle_rad,
                             std::span<const double> cadence_rpm, double from_s, LatencyPoint& point) {
  const std::size_t first = model::index_at(t_s, from_s);
  const std::size_t last = std::min(t_s.size(), cadence_rpm.size());
  if (last < first + 8)
    throw std::invalid_argument(fmt::format("steady cadence: {} samples after t = {} s (at least 8)",
                                            last > first ? last - first : 0, from_s));
  double sum = 0.0;
  for (std::size_t k = first; k < last; ++k) sum += cadence_rpm[k];
  const double mean = sum / static_cast<double>(last - first);
  const std::vector<double> level(cadence_rpm.size(), mean);
  point.mean_cadence_rpm = mean;
  point.ripple_rpm = model::rms_difference(cadence_rpm, level, first, last);
  point.first_harmonic_rpm = model::angle_harmonic_amplitude(t_s, angle_rad, cadence_rpm, first, last, 1);
  point.second_harmonic_rpm = model::angle_harmonic_amplitude(t_s, angle_rad, cadence_rpm, first, last, 2);
}

std::optional<std::size_t> choose_latency(const std::vector<LatencyPoint>& points, double cadence_tolerance) {
  double top = -1.0;
  for (const LatencyPoint& p : points) {
    if (p.completed) top = std::max(top, p.mean_cadence_rpm);
  }
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const LatencyPoint& p = points[i];
    if (!p.completed || p.mean_cadence_rpm < (1.0 - cadence_tolerance) * top) continue;
    if (!best || p.ripple_rpm < points[*best].ripple_rpm) best = i;
  }
  return best;
}

}  // namespace fesctl::sessions
