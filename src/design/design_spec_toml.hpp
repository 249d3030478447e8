#pragma once
// The TOML form of a design problem (docs/design.md, examples/design/*.toml):
//
//   description = "..."                       # optional
//   [plant]
//   num = [0.0035]                            # B, lowest power of q^-1 first
//   den = [1.0, -0.985]                       # A
//   nk = 3
//   Ts_s = 0.05
//   disturbance = ["integrator", { sinusoid_rad_s = 5.24 }]   # optional D for (C2)
//   [controller]
//   method = "lqg" | "pole_placement"
//   rho = 0.1
//   Rd = "integrator"                         # R̄_d: factor or list of factors
//   Sd = { sinusoid_rad_s = 5.24 }            # S̄_d
//   observer_rise_time_s = 1.0                # t_r of C (LQG) or A_o
//   reference_rise_time_s = 2.0               # t_r of A_r
//   closed_loop_rise_time_s = 1.0             # t_r of Ā_cl (pole placement, complete)
//   separation = "complete" | "incomplete"
//   cancel = "none" | "poles" | "zeros" | "well_damped"
//   u_min = 0.0   u_max = 500.0   gain_scale = 1.0
//   observer_order / reference_order / closed_loop_order = 1 | 2      (default 2)
//   anti_windup = "observer" | "deadbeat"
//   cancel_max_radius = 0.9   cancel_min_damping = 0.5
//   [repetitive]                              # optional plug-in
//   period_samples = 75   gain = 0.2   q_filter = "unity" | "fir3"
//   cancel_max_radius = 0.9   cancel_min_damping = 0.3
//
// A factor is "integrator" (1 - q^-1), "nyquist" (1 + q^-1), { sinusoid_rad_s = W },
// { period_samples = N }, a coefficient array [1, -1.9, 1], "none", or a list of these.
// Unknown keys and wrong types are rejected with std::invalid_argument naming file, line,
// full key and value (config::TomlReader: "t.toml:9: controller.rho = 'big': must be a number").
#include <string>

#include "fesctl/design/design_spec.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace fesctl::design {

struct DesignProblem {
  model::TransferFunction plant;
  DesignSpec spec;
  std::string description;
};

/// Parses TOML text; source names the file in error messages.
DesignProblem parse_design_problem(const std::string& toml_text, const std::string& source = "spec");
DesignProblem load_design_problem(const std::string& path);

}  // namespace fesctl::design
