#include "fesctl/stim/virtual_static_interval.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::stim {

namespace {
/// angle + 2 pi m with m chosen to land within pi of target.
double near_to(double angle_rad, double target_rad) {
  return target_rad + std::remainder(angle_rad - target_rad, kTwoPi);
}
}  // namespace

std::vector<VirtualStaticInterval> virtual_static_intervals(std::span<const double> t_s,
                                                            std::span<const double> angle_rad,
                                                            std::span<const double> cadence_rpm,
                                                            std::span<const double> pulse_width_us,
                                                            double latency_s, double specified_start_rad,
                                                            double specified_stop_rad) {
  const std::size_t n = t_s.size();
  if (angle_rad.size() != n || cadence_rpm.size() != n || pulse_width_us.size() != n)
    throw std::invalid_argument(
        "virtual static intervals: the time, angle, cadence and pulse-width columns differ in length");
  if (!std::isfinite(latency_s) || latency_s < 0.0)
    throw std::invalid_argument("virtual static intervals: latency " + std::to_string(latency_s) +
                                " s must be >= 0");
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(t_s[k]) || !std::isfinite(angle_rad[k]) || !std::isfinite(cadence_rpm[k]) ||
        !std::isfinite(pulse_width_us[k]))
      throw std::invalid_argument("virtual static intervals: sample " + std::to_string(k) + " is not finite");
  // (4.4) reversed: the static angle whose rotated interval the sampled angle stood at
  const auto static_angle = [&](std::size_t k) {
    return angle_rad[k] + latency_s * rpm_to_rad_s(cadence_rpm[k]);
  };
  std::vector<VirtualStaticInterval> out;
  std::size_t k = 0;
  while (k < n) {
    if (!(pulse_width_us[k] > 0.0)) {
      ++k;
      continue;
    }
    const std::size_t first = k;
    while (k < n && pulse_width_us[k] > 0.0) ++k;
    const std::size_t last = k - 1;
    if (first == 0 || k == n) continue;  // cut by the record
    VirtualStaticInterval v;
    v.first_pulse_t_s = t_s[first];
    v.last_pulse_t_s = t_s[last];
    v.pulses = static_cast<int>(last - first + 1);
    v.start_rad = near_to(static_angle(first), specified_start_rad);
    v.stop_rad = near_to(static_angle(last), specified_stop_rad);
    v.length_rad = wrap_angle(v.stop_rad - v.start_rad);
    out.push_back(v);
  }
  return out;
}

}  // namespace fesctl::stim
