// Seed 003 §3 on the virtual knee: identify at Theta^s = 0.7 (40 s PRBS, ARX 2/0/2), design
// C1-C3 of Table 1 from the identified model with the design module (the specs of
// examples/design/knee_c*.toml), and run them. The paper's observations, on this virtual knee:
// C1 tracks over Theta 0.55..0.9 and loses stability below (the paper: 0.3..0.9, unstable below
// 0.3; docs/knee.md says why the virtual knee's range is narrower), C2 is unstable at low
// extension (Fig. 6) and C3 (k_p = 0.5) is not (Fig. 7), here at Theta = 0.45.
#include <gtest/gtest.h>

#include <iostream>
#include <vector>

#include "allocation_counter.hpp"
#include "fesctl/design/design.hpp"
#include "fesctl/design/design_spec_toml.hpp"
#include "fesctl/ident/arx.hpp"
#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/plants/knee_experiments.hpp"
#include "fesctl/simulation/knee_closed_loop.hpp"

namespace fesctl::simulation {
namespace {

model::TransferFunction identified_knee() {
  plants::VirtualKnee knee(plants::knee_preset("IFAC2000"), 3);
  const plants::KneeRecord ramp = plants::run_knee_ramp(knee, 60.0);
  const plants::KneeOperatingPoint op = plants::knee_operating_point_from_ramp(ramp, 0.7);
  ident::PrbsOptions o;
  o.samples = 400;
  o.hold_samples = 2;
  o.mean = op.pulse_width_us;
  o.amplitude = 15.0;
  plants::VirtualKnee fresh(plants::knee_preset("IFAC2000"), 3);
  const plants::KneeRecord rec = plants::run_knee_prbs(fresh, op.pulse_width_us, ident::prbs(o));
  std::vector<double> u(rec.pulse_width_us), y(rec.angle);
  double mu = 0.0, my = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) mu += u[k], my += y[k];
  for (std::size_t k = 0; k < u.size(); ++k) {
    u[k] -= mu / static_cast<double>(u.size());
    y[k] -= my / static_cast<double>(y.size());
  }
  ident::ModelOrders orders;
  orders.na = 2;
  orders.nb = 0;
  orders.nk = 2;
  return ident::arx(ident::Dataset(u, y, rec.Ts_s), orders).model.plant();
}

design::Design knee_controller(const model::TransferFunction& plant, const char* spec_file) {
  const design::DesignProblem problem = design::load_design_problem(spec_file);
  return design::design_controller(plant, problem.spec);
}

std::vector<double> hold(std::vector<std::pair<double, double>> levels_and_seconds, double Ts_s) {
  std::vector<double> r;
  for (auto [level, seconds] : levels_and_seconds) {
    r.insert(r.end(), static_cast<std::size_t>(std::lround(seconds / Ts_s)), level);
  }
  return r;
}

class KneeControllers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { plant_ = new model::TransferFunction(identified_knee()); }
  static void TearDownTestSuite() { delete plant_; }
  static model::TransferFunction* plant_;
};
model::TransferFunction* KneeControllers::plant_ = nullptr;

TEST_F(KneeControllers, C1TracksFrom055To09) {
  const design::Design c1 = knee_controller(*plant_, "examples/design/knee_c1.toml");
  control::Rst rst(c1.rst);
  plants::VirtualKnee knee(plants::knee_preset("IFAC2000"), 5);
  const std::vector<double> r = hold({{0.6, 3}, {0.7, 8}, {0.9, 8}, {0.6, 8}, {0.55, 8}, {0.8, 8}}, 0.1);
  const KneeLoopRecord rec = run_knee_closed_loop(knee, rst, r);
  // The end of every hold: within 0.03 of the reference, no sustained oscillation.
  double t = 3.0;
  for (double level : {0.7, 0.9, 0.6, 0.55, 0.8}) {
    t += 8.0;
    const KneeOscillation o = knee_oscillation(rec, t - 3.0, t);
    std::cout << "C1 at " << level << ": rms error " << o.rms_error << ", p2p " << o.peak_to_peak << "\n";
    EXPECT_LT(o.rms_error, 0.03) << level;
    EXPECT_LT(o.peak_to_peak, 0.03) << level;
  }
  // Below Theta = 0.5 the plant gain (and its resonance) outgrow C1's margins: at 0.4 the loop
  // oscillates between the pulse-width limits.
  control::Rst low_rst(c1.rst);
  plants::VirtualKnee low_knee(plants::knee_preset("IFAC2000"), 5);
  const KneeLoopRecord low = run_knee_closed_loop(low_knee, low_rst, hold({{0.7, 3}, {0.4, 27}}, 0.1));
  EXPECT_GT(knee_oscillation(low, 20.0, 30.0).peak_to_peak, 0.1);
}

TEST_F(KneeControllers, C2IsUnstableAtLowExtensionAndC3IsNot) {
  const std::vector<double> r = hold({{0.7, 3}, {0.45, 27}}, 0.1);
  const design::Design c2 = knee_controller(*plant_, "examples/design/knee_c2.toml");
  const design::Design c3 = knee_controller(*plant_, "examples/design/knee_c3.toml");
  control::Rst rst2(c2.rst), rst3(c3.rst);
  plants::VirtualKnee knee2(plants::knee_preset("IFAC2000"), 5), knee3(plants::knee_preset("IFAC2000"), 5);
  const KneeLoopRecord run2 = run_knee_closed_loop(knee2, rst2, r);
  const KneeLoopRecord run3 = run_knee_closed_loop(knee3, rst3, r);
  const KneeOscillation o2 = knee_oscillation(run2, 20.0, 30.0);
  const KneeOscillation o3 = knee_oscillation(run3, 20.0, 30.0);
  std::cout << "C2 at 0.45: p2p " << o2.peak_to_peak << ", growth " << o2.growth << ", saturated "
            << run2.saturated_samples << "; C3: p2p " << o3.peak_to_peak << ", rms error "
            << o3.rms_error << "\n";
  // C2: a sustained (or growing) oscillation of more than 0.1 in Theta over the last 10 s.
  EXPECT_GT(o2.peak_to_peak, 0.1);
  EXPECT_GT(o2.growth, 0.7);
  // C3: settled at the reference.
  EXPECT_LT(o3.peak_to_peak, 0.03);
  EXPECT_LT(o3.rms_error, 0.03);
}

TEST_F(KneeControllers, LoopRejectsPushesAndLifts) {
  const design::Design c1 = knee_controller(*plant_, "examples/design/knee_c1.toml");
  control::Rst rst(c1.rst);
  plants::VirtualKnee knee(plants::knee_preset("IFAC2000"), 7);
  const std::vector<double> r(200, 0.7);
  std::vector<double> m(200, 0.0);
  for (std::size_t k = 40; k < 60; ++k) m[k] = -2.0;   // pushing the leg down (Fig. 5)
  for (std::size_t k = 100; k < 120; ++k) m[k] = 2.0;  // lifting it up
  const KneeLoopRecord rec = run_knee_closed_loop(knee, rst, r, m);
  EXPECT_LT(rec.angle[45], 0.68);
  EXPECT_NEAR(rec.angle[58], 0.7, 0.03);  // integral action restores the angle under the push
  EXPECT_NEAR(rec.angle[199], 0.7, 0.02);
}

}  // namespace
}  // namespace fesctl::simulation
