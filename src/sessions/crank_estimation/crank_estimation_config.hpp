#pragma once
// The session file of `fesctl session crank-estimation` (thesis §5.4.3-5.4.4 on the
// virtual motorised ergometer with a virtual rider). Keys declared once
// (config/option.hpp): unknown keys and values out of bounds are rejected by name;
// docs/sessions.md's key table is generated from the declaration.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/simulation/crank_estimation_trial.hpp"

namespace fesctl::sessions {

struct CrankEstimationConfig {
  std::string subject = "S1";
  std::uint64_t seed = 1;
  double test_duration_s = 40.0;
  double angle_threshold_deg = 5.0;
  int lut_bins = 36;
  double k_omega_random_walk_variance = 1e-4;
  double passive_duration_s = 60.0;
  double active_duration_s = 30.0;
  std::vector<double> test_b_pulse_widths_us{280.0, 270.0, 276.0};

  /// The declared bounds, then the relations; throws std::invalid_argument naming the key.
  void validate() const;
  simulation::CrankEstimationOptions options() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(subject).doc("virtual rider preset (\"S1\", \"S2\")"));
    a->Visit(FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc("seeds the virtual rider; --seed overrides"));
    a->Visit(FESCTL_NVP(test_duration_s)
                 .at_least(35)
                 .at_most(600)
                 .in_unit("s")
                 .doc("Tests A and B (A stimulates 15-32 s; convergence must come 10 s before the end)"));
    a->Visit(FESCTL_NVP(angle_threshold_deg)
                 .above(0)
                 .at_most(45)
                 .in_unit("deg")
                 .doc("converged: the angle error stays below this"));
    a->Visit(FESCTL_NVP(lut_bins).at_least(4).at_most(360).doc("bins of the passive-torque table (5.28)"));
    a->Visit(FESCTL_NVP(k_omega_random_walk_variance)
                 .at_least(-1)
                 .at_most(0.01)
                 .doc("R_w's k_omega entry per 5 ms step; negative: the thesis's 0.001"));
    a->Visit(FESCTL_NVP(passive_duration_s)
                 .at_least(15)
                 .at_most(600)
                 .in_unit("s")
                 .doc("Test P, passive cycling at 40 rpm (the table from 10 s on)"));
    a->Visit(FESCTL_NVP(active_duration_s)
                 .at_least(10)
                 .at_most(600)
                 .in_unit("s")
                 .doc("stimulated cycling after Test P (evaluated from 5 s on)"));
    a->Visit(FESCTL_NVP(test_b_pulse_widths_us)
                 .at_least(0)
                 .at_most(500)
                 .in_unit("us")
                 .doc("Test B's three pulse-width levels (from 6 s, 19 s, 29 s; 3 s ramps)"));
  }
};

CrankEstimationConfig parse_crank_estimation_config(const std::string& toml_text,
                                                    const std::string& source_name);
CrankEstimationConfig load_crank_estimation_config(const std::string& path);
nlohmann::json crank_estimation_config_to_json(const CrankEstimationConfig& config);
/// Markdown table of every key (docs/sessions.md).
std::string crank_estimation_config_keys_markdown();

}  // namespace fesctl::sessions
