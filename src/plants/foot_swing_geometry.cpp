#include "fesctl/plants/foot_swing_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fesctl::plants {

namespace {
void require(bool ok, const char* field, double value, const char* what) {
  if (!ok)
    throw std::invalid_argument(std::string(field) + " must be " + what + ", got " +
                                std::to_string(value));
}
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

void FootSwingGeometry::validate() const {
  require(foot_length_m > 0.0 && std::isfinite(foot_length_m), "FootSwingGeometry.foot_length_m",
          foot_length_m, "> 0");
  require(ankle_height_start_m >= 0.0, "FootSwingGeometry.ankle_height_start_m",
          ankle_height_start_m, ">= 0");
  require(ankle_height_end_m >= 0.0, "FootSwingGeometry.ankle_height_end_m", ankle_height_end_m,
          ">= 0");
  require(ankle_height_bump_m >= 0.0, "FootSwingGeometry.ankle_height_bump_m",
          ankle_height_bump_m, ">= 0");
  require(pitch_max_deg > pitch_min_deg, "FootSwingGeometry.pitch_max_deg", pitch_max_deg,
          "> pitch_min_deg");
}

double FootSwingGeometry::ankle_height_m(double s) const {
  const double t = std::clamp(s, 0.0, 1.0);
  return ankle_height_end_m + (ankle_height_start_m - ankle_height_end_m) * (1.0 - t) * (1.0 - t) +
         ankle_height_bump_m * std::sin(std::numbers::pi * t);
}

double FootSwingGeometry::toe_contact_pitch_rad(double s) const {
  return -std::asin(std::min(ankle_height_m(s) / foot_length_m, 1.0));
}

double FootSwingGeometry::normalise_pitch(double pitch) const {
  const double lo = pitch_min_deg * kDegToRad, hi = pitch_max_deg * kDegToRad;
  return (pitch - lo) / (hi - lo);
}

double FootSwingGeometry::pitch_rad(double normalised) const {
  const double lo = pitch_min_deg * kDegToRad, hi = pitch_max_deg * kDegToRad;
  return lo + normalised * (hi - lo);
}

std::vector<double> FootSwingGeometry::toe_contact_curve(int pass_length) const {
  validate();
  if (pass_length < 1)
    throw std::invalid_argument("toe_contact_curve: pass_length must be >= 1, got " +
                                std::to_string(pass_length));
  std::vector<double> c(static_cast<std::size_t>(pass_length));
  for (int k = 1; k <= pass_length; ++k)
    c[static_cast<std::size_t>(k - 1)] =
        normalise_pitch(toe_contact_pitch_rad(static_cast<double>(k) / pass_length));
  return c;
}

void SwingReferenceShape::validate() const {
  require(std::isfinite(start) && std::isfinite(peak) && std::isfinite(end),
          "SwingReferenceShape.peak", peak, "finite (start, peak, end)");
  require(rise_fraction > 0.0 && rise_fraction <= 1.0, "SwingReferenceShape.rise_fraction",
          rise_fraction, "in (0, 1]");
}

std::vector<double> SwingReferenceShape::samples(int pass_length) const {
  validate();
  if (pass_length < 1)
    throw std::invalid_argument("SwingReferenceShape: pass_length must be >= 1, got " +
                                std::to_string(pass_length));
  std::vector<double> r(static_cast<std::size_t>(pass_length));
  for (int k = 1; k <= pass_length; ++k) {
    const double s = static_cast<double>(k) / pass_length;
    double value;
    if (s <= rise_fraction) {
      value = start + (peak - start) * 0.5 * (1.0 - std::cos(std::numbers::pi * s / rise_fraction));
    } else {
      const double t = rise_fraction < 1.0 ? (s - rise_fraction) / (1.0 - rise_fraction) : 1.0;
      value = peak + (end - peak) * t * t;
    }
    r[static_cast<std::size_t>(k - 1)] = value;
  }
  return r;
}

}  // namespace fesctl::plants
