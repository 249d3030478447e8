// Design and analyse the LQG cadence controller for the trike model M1
// (Schauer et al., at 2002 Tabelle 2; thesis §2.3.8, §6.3) with the installed library.
#include <cstdio>
#include <exception>

#include "fesctl/design/design.hpp"
#include "fesctl/design/design_spec_toml.hpp"

namespace {

// The same problem as examples/design/m1_cadence_lqg.toml, written inline.
constexpr const char* kProblem = R"(
[plant]
num = [0.0035]
den = [1.0, -0.985]
nk = 3
Ts_s = 0.05
disturbance = ["integrator", { sinusoid_rad_s = 5.24 }]

[controller]
method = "lqg"
rho = 0.1
Rd = "integrator"
Sd = { sinusoid_rad_s = 5.24 }
observer_rise_time_s = 1.0
reference_rise_time_s = 2.0
u_min = 0.0
u_max = 500.0
)";

}  // namespace

int main() {
  try {
    using namespace fesctl;
    const design::DesignProblem problem = design::parse_design_problem(kProblem, "m1_lqg");
    const design::Design d = design::design_controller(problem.plant, problem.spec);
    std::printf("R = %s\nS = %s\nT = %s\n", d.rst.R.to_string().c_str(),
                d.rst.S.to_string().c_str(), d.rst.T.to_string().c_str());
    const design::Analysis& a = *d.analysis;
    std::printf("stable: %s, %zu closed-loop poles\n", a.stable ? "yes" : "no",
                a.closed_loop_poles.size());
    std::printf("gain margin %.3f at %.3f rad/s, phase margin %.2f deg at %.3f rad/s\n",
                a.margins.gain, a.margins.w_phase_crossover_rad_s, a.margins.phase_deg,
                a.margins.w_gain_crossover_rad_s);
    std::printf("max|S| %.3f at %.3f rad/s, delay margin %.3f s\n", a.margins.max_sensitivity,
                a.margins.w_max_sensitivity_rad_s, a.margins.delay_s);
    std::printf("reference step: rise time %.3f s, overshoot %.2f %%\n",
                a.reference_step.rise_time_s, a.reference_step.overshoot_pct);
    const auto violations = design::margin_violations(a);
    std::printf("meets the thesis' robustness goal (max|S| < 2): %s\n",
                violations.empty() ? "yes" : "no");
    return a.stable && violations.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "design_m1_lqg: %s\n", e.what());
    return 1;
  }
}
