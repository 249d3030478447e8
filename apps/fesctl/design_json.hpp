#pragma once
// The one serialisation of design::Margins, shared by `fesctl design` ("margins") and
// `fesctl model margins`, so both print the same keys. Margins that do not exist (no
// crossover: +inf) are null.
//
// Header-only: apps/fesctl/CMakeLists.txt compiles main.cpp, command_registry.cpp and
// cmd_*.cpp only.
#include <cmath>
#include <nlohmann/json.hpp>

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
          {"w_max_sensitivity_rad_s", m.w_max_sensitivity_rad_s}};
}

}  // namespace fesctl::app
