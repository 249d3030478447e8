// Run an RST loop against a model and print the step metrics: the pole-placement
// controller for M1 (at 2002 Tabelle 2) stepped sample by sample with control::Rst
// (thesis (2.76)-(2.77)) against the plant simulated by model::StreamingFilter, then the
// reference step's rise time, overshoot and settling time from model::step_info.
#include <cstdio>
#include <exception>
#include <vector>

#include "fesctl/control/rst.hpp"
#include "fesctl/design/design.hpp"
#include "fesctl/design/design_spec_toml.hpp"
#include "fesctl/model/filter.hpp"
#include "fesctl/model/step_info.hpp"

namespace {

constexpr const char* kProblem = R"(
[plant]
num = [0.0035]
den = [1.0, -0.985]
nk = 3
Ts_s = 0.05

[controller]
method = "pole_placement"
Rd = "integrator"
closed_loop_rise_time_s = 1.5
reference_rise_time_s = 2.0
u_min = 0.0
u_max = 500.0
)";

}  // namespace

int main() {
  try {
    using namespace fesctl;
    const design::DesignProblem problem = design::parse_design_problem(kProblem, "m1_pp");
    const design::Design d = design::design_controller(problem.plant, problem.spec);
    control::Rst controller(d.rst);
    model::StreamingFilter plant(problem.plant.delayed_numerator(), problem.plant.A());

    // A 10 rpm reference step from rest, 30 s at Ts = 50 ms.
    const double Ts_s = problem.plant.Ts_s();
    const double step_rpm = 10.0;
    std::vector<double> cadence_rpm;
    double y = 0.0;
    for (int k = 0; k < 600; ++k) {
      const double u_us = controller.step(step_rpm, y);
      cadence_rpm.push_back(y);
      y = plant.step(u_us);
    }
    const model::StepInfo info = model::step_info(cadence_rpm, Ts_s, step_rpm);
    std::printf("final cadence %.4f rpm for a %.1f rpm step\n", cadence_rpm.back(), step_rpm);
    std::printf("rise time %.3f s, overshoot %.2f %%, settling time %.3f s\n", info.rise_time_s,
                info.overshoot_pct, info.settling_time_s);
    std::printf("designed reference step: rise time %.3f s\n",
                d.analysis->reference_step.rise_time_s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rst_loop_step: %s\n", e.what());
    return 1;
  }
}
