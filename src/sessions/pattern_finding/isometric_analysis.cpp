#include "fesctl/sessions/pattern_finding/isometric_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::sessions {

namespace {

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json IsometricPoint::to_json() const {
  return {{"angle_deg", angle_deg},
          {"force_N", force_N},
          {"opposing_N", number_or_null(opposing_N)},
          {"coactivation", number_or_null(coactivation)},
          {"kept", kept}};
}

double wrap_deg(double angle_deg) {
  const double w = std::fmod(angle_deg, 360.0);
  return w < 0.0 ? w + 360.0 : w;
}

double span_deg(double start_deg, double stop_deg) {
  const double s = wrap_deg(stop_deg - start_deg);
  return s == 0.0 ? 360.0 : s;
}

KeptInterval keep_sub_interval(std::vector<IsometricPoint>& points, double step_deg,
                               double min_force_fraction, double max_coactivation) {
  if (points.empty()) throw std::invalid_argument("keep_sub_interval: no measured angle");
  if (!(step_deg > 0.0))
    throw std::invalid_argument(fmt::format("keep_sub_interval: step_deg = {}", step_deg));
  KeptInterval out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].force_N > out.peak_force_N) {
      out.peak_force_N = points[i].force_N;
      out.peak_index = i;
    }
  }
  for (IsometricPoint& p : points) {
    const bool worthwhile = out.peak_force_N > 0.0 && p.force_N >= min_force_fraction * out.peak_force_N;
    const bool little_coactivation = !std::isfinite(p.coactivation) || p.coactivation <= max_coactivation;
    p.kept = worthwhile && little_coactivation;
  }
  std::size_t best_len = 0;
  bool best_has_peak = false;
  for (std::size_t i = 0; i < points.size();) {
    if (!points[i].kept) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < points.size() && points[j + 1].kept) ++j;
    const std::size_t len = j - i + 1;
    const bool has_peak = out.peak_index >= i && out.peak_index <= j;
    if (len > best_len || (len == best_len && has_peak && !best_has_peak)) {
      best_len = len;
      best_has_peak = has_peak;
      out.first = i;
      out.last = j;
    }
    i = j + 1;
  }
  out.found = best_len > 0;
  if (out.found) {
    out.start_deg = wrap_deg(points[out.first].angle_deg - 0.5 * step_deg);
    out.stop_deg = wrap_deg(points[out.last].angle_deg + 0.5 * step_deg);
  }
  return out;
}

ForceCurrentLine force_current_line(double current_a_mA, double force_a_N, double current_b_mA,
                                    double force_b_N) {
  ForceCurrentLine line;
  if (!(current_a_mA != current_b_mA) || !std::isfinite(force_a_N) || !std::isfinite(force_b_N)) return line;
  line.slope_N_per_mA = (force_a_N - force_b_N) / (current_a_mA - current_b_mA);
  line.valid = line.slope_N_per_mA > 0.0;
  if (line.valid) line.threshold_mA = current_a_mA - force_a_N / line.slope_N_per_mA;
  return line;
}

std::optional<double> current_for_force(const ForceCurrentLine& line, double force_N, double max_mA) {
  if (!line.valid || !std::isfinite(force_N)) return std::nullopt;
  const double current = line.threshold_mA + force_N / line.slope_N_per_mA;
  return std::clamp(current, 0.0, max_mA);
}

}  // namespace fesctl::sessions
