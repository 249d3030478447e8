#pragma once
// The one serialisation of a design and its analysis: `fesctl design --json` prints it, the
// Python package (python/) hands it out as a dict, so both carry the same keys
// (docs/design.md). Margins that do not exist (no crossover: +inf) are null.
#include <nlohmann/json.hpp>
#include <span>

#include "fesctl/design/closed_loop.hpp"
#include "fesctl/design/design.hpp"
#include "fesctl/design/design_spec_toml.hpp"

namespace fesctl::design {

/// "gain", "w_phase_crossover_rad_s", "phase_deg", "w_gain_crossover_rad_s", "delay_s",
/// "max_sensitivity", "w_max_sensitivity_rad_s" (2.16)-(2.20), and the plant-gain interval
/// "gain_lower", "gain_upper", "open_loop_unstable_poles" (Nyquist); shared by `fesctl design`
/// ("margins") and `fesctl model margins`.
nlohmann::json to_json(const Margins& m);

/// The body of `fesctl design --json` for an analysed design d of problem: RST, factors,
/// closed-loop poles, margins, reference step, repetitive stability (2.68), |S|, |T|, |W|,
/// |Sv|, |Wv| at each of at_w_rad_s ("at") and, when plant_gains is not empty, the
/// closed-loop stability with the plant gain scaled by each ("robustness").
/// Throws std::invalid_argument when d carries no analysis.
nlohmann::json design_to_json(const DesignProblem& problem, const Design& d,
                              std::span<const double> at_w_rad_s = {},
                              std::span<const double> plant_gains = {});

}  // namespace fesctl::design
