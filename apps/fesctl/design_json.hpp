#pragma once
// The one serialisation of design::Margins, shared by `fesctl design` ("margins") and
// `fesctl model margins`, so both print the same keys. Margins that do not exist (no
// crossover: +inf) are null.
//
// Header-only: apps/fesctl/CMakeLists.txt compiles main.cpp, command_registry.cpp and
// cmd_*.cpp only.
#include <cmath>
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include <string>

#include "fesctl/design/closed_loop.hpp"

namespace fesctl::app {

inline nlohmann::json to_json(const design::Margins& m) {
  auto finite_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"gain", finite_or_null(m.gain)},
          {"w_phase_crossover_rad_s", m.w_phase_crossover_rad_s},
          {"phase_deg", finite_or_null(m.phase_deg)},
          {"w_gain_crossover_rad_s", m.w_gain_crossover_rad_s},
          {"delay_s", finite_or_null(m.delay_s)},
          {"max_sensitivity", m.max_sensitivity},
          {"w_max_sensitivity_rad_s", m.w_max_sensitivity_rad_s},
          // null: unbounded (upper) or the loop is unstable at the nominal gain (both)
          {"gain_lower", std::isnan(m.gain_lower) ? nlohmann::json(nullptr) : nlohmann::json(m.gain_lower)},
          {"gain_upper", finite_or_null(m.gain_upper)},
          {"open_loop_unstable_poles", m.open_loop_unstable_poles}};
}

/// "(0.96, 3.1)" — the plant-gain factors for which the loop stays stable.
inline std::string gain_interval_text(const design::Margins& m) {
  if (std::isnan(m.gain_lower)) return "none (unstable at the nominal gain)";
  const std::string upper =
      std::isfinite(m.gain_upper) ? fmt::format("{:.4g}", m.gain_upper) : std::string("inf");
  return fmt::format("({:.4g}, {}) x plant gain, {} open-loop unstable pole{}", m.gain_lower, upper,
                     m.open_loop_unstable_poles, m.open_loop_unstable_poles == 1 ? "" : "s");
}

}  // namespace fesctl::app
