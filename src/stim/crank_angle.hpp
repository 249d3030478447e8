#pragma once
// Crank-angle arithmetic. Angles are in radians inside fesctl, degrees only at the edges
// (files, command line). The crank angle counts in the cycling direction; zero is the
// position where the crank arms are horizontal and the right crank points towards the hip
// (Schauer thesis §4.4.3, Fig. 4.12).
#include <numbers>

namespace fesctl::stim {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }
/// rpm -> rad/s.
constexpr double rpm_to_rad_s(double rpm) { return rpm * kTwoPi / 60.0; }
constexpr double rad_s_to_rpm(double rad_s) { return rad_s * 60.0 / kTwoPi; }

/// The angle mapped into [0, 2 pi).
double wrap_angle(double angle_rad) noexcept;

/// True when angle lies in the crank-angle interval that starts at start_rad and runs in
/// the cycling direction to stop_rad: [start, stop) taken modulo 2 pi, so an interval may
/// wrap through zero (Table 6.1: left gluteus 270-0 degrees). start == stop is empty.
bool in_crank_interval(double angle_rad, double start_rad, double stop_rad) noexcept;

/// Length of the interval [start, stop) in the cycling direction, in [0, 2 pi).
double crank_interval_length(double start_rad, double stop_rad) noexcept;

}  // namespace fesctl::stim
