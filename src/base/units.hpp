#pragma once
// Unit conversions at the edges of fesctl. Inside, angles are radians and angular speeds
// rad/s; files, plots and operators use degrees and rpm (docs/architecture.md).
#include <numbers>

namespace fesctl::base {

inline constexpr double kRadPerSPerRpm = 2.0 * std::numbers::pi / 60.0;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

constexpr double rpm_to_rad_s(double cadence_rpm) noexcept { return cadence_rpm * kRadPerSPerRpm; }
constexpr double rad_s_to_rpm(double omega_rad_s) noexcept { return omega_rad_s / kRadPerSPerRpm; }
constexpr double deg_to_rad(double angle_deg) noexcept { return angle_deg * kRadPerDeg; }
constexpr double rad_to_deg(double angle_rad) noexcept { return angle_rad / kRadPerDeg; }
// Revolutions per second, the unit the thesis uses for ω_r in some places (thesis §6.4).
constexpr double rpm_to_rev_s(double cadence_rpm) noexcept { return cadence_rpm / 60.0; }

}  // namespace fesctl::base
