#include "fesctl/stim/crank_angle.hpp"

#include <cmath>

namespace fesctl::stim {

double wrap_angle(double angle_rad) noexcept {
  double a = std::fmod(angle_rad, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  if (a >= kTwoPi) a = 0.0;  // fmod of a value just below a multiple of 2 pi
  return a;
}

bool in_crank_interval(double angle_rad, double start_rad, double stop_rad) noexcept {
  const double length = crank_interval_length(start_rad, stop_rad);
  const double offset = wrap_angle(angle_rad - start_rad);
  return offset < length;
}

double crank_interval_length(double start_rad, double stop_rad) noexcept {
  return wrap_angle(stop_rad - start_rad);
}

}  // namespace fesctl::stim
