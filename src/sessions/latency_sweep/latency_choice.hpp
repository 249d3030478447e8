#pragma once
// The evaluation of one latency-sweep trial and the choice of T_L (thesis §4.4.3: "a value
// of T_L which gives a high cycling speed with smooth motion"): over the steady part of a
// trial the mean cadence and the ripple (standard deviation of the cadence about its mean,
// with the amplitudes of its first and second crank-angle harmonics, §4.6.2); the chosen
// T_L has the least ripple among the completed trials whose mean cadence is within a
// tolerance of the highest. Offline code: allocates, throws std::invalid_argument.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fesctl::sessions {

struct LatencyPoint {
  double latency_ms = 0.0;
  bool completed = false;  ///< the trial ran to its end (not stopped by the supervisor)
  std::string stop_reason;
  double mean_cadence_rpm = 0.0;                               ///< over the steady part
  double ripple_rpm = 0.0;                                     ///< standard deviation of the cadence over it
  double first_harmonic_rpm = 0.0, second_harmonic_rpm = 0.0;  ///< at once and twice the cadence
  nlohmann::json to_json() const;
};

/// Mean, ripple and harmonics of the samples with t >= from_s. Throws when fewer than 8
/// samples lie there.
void evaluate_steady_cadence(std::span<const double> t_s, std::span<const double> angle_rad,
                             std::span<const double> cadence_rpm, double from_s, LatencyPoint& point);

/// Index of the chosen point; nullopt when no trial completed.
std::optional<std::size_t> choose_latency(const std::vector<LatencyPoint>& points, double cadence_tolerance);

}  // namespace fesctl::sessions
