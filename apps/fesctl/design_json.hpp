#pragma once
// Text forms of a design's analysis for the command line (the JSON form is
// design::to_json in src/design/design_json.hpp).
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "fesctl/design/closed_loop.hpp"

namespace fesctl::app {

/// "(0.96, 3.1) x plant gain, 0 open-loop unstable poles": the plant-gain factors for which
/// the loop stays stable (Nyquist criterion with the open-loop unstable poles counted).
inline std::string gain_interval_text(const design::Margins& m) {
  if (std::isnan(m.gain_lower)) return "none (unstable at the nominal gain)";
  const std::string upper =
      std::isfinite(m.gain_upper) ? fmt::format("{:.4g}", m.gain_upper) : std::string("inf");
  return fmt::format("({:.4g}, {}) x plant gain, {} open-loop unstable pole{}", m.gain_lower, upper,
                     m.open_loop_unstable_poles, m.open_loop_unstable_poles == 1 ? "" : "s");
}

}  // namespace fesctl::app
