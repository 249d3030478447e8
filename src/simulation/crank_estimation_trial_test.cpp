#include "fesctl/simulation/crank_estimation_trial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace fesctl::simulation {
namespace {

// The procedure's numbers are printed (docs/ergometer.md quotes them from this test).
const CrankEstimationResult& result() {
  static const CrankEstimationResult r = [] {
    CrankEstimationResult x = run_crank_estimation(CrankEstimationOptions{});
    std::cout << to_json(x).dump(2) << "\n";
    return x;
  }();
  return r;
}

TEST(CrankEstimationTrial, AngleErrorStaysBelowFiveDegreesAfterConvergenceInBothTestsAndConfigurations) {
  ASSERT_EQ(result().tests.size(), 4u);
  for (const CrankEstimationTest& t : result().tests) {
    SCOPED_TRACE(t.name + "/" + t.sensors);
    EXPECT_TRUE(t.converged);
    // The thesis reports convergence after about 8 s with the sector disk (Fig. 5.15).
    EXPECT_LT(t.convergence_time_s, 15.0);
    EXPECT_LT(t.angle_error_deg_max_after_convergence, 5.0);
    EXPECT_LE(t.angle_error_deg_rms_after_convergence, t.angle_error_deg_max_after_convergence);
    EXPECT_EQ(t.synchronisation_losses, 0u);
  }
}

TEST(CrankEstimationTrial, TestBCyclesAtChangingSpeeds) {
  for (const CrankEstimationTest& t : result().tests) {
    if (t.name != "B") continue;
    EXPECT_GT(t.cadence_true_rpm_max - t.cadence_true_rpm_min, 10.0) << t.sensors;
    EXPECT_GT(t.cadence_true_rpm_min, 5.0) << t.sensors;  // kept cycling
  }
}

TEST(CrankEstimationTrial, KOmegaFollowsTheLoadDependentBias) {
  for (const CrankEstimationTest& t : result().tests) {
    SCOPED_TRACE(t.name + "/" + t.sensors);
    EXPECT_NEAR(t.k_omega_final, t.k_omega_true, 0.03);
    if (t.name != "A") continue;
    // The rider working against the motor reverses the current: with R^ < R the sensed
    // cadence (5.4) drops and k_omega = omega / omega_T rises (thesis Fig. 5.14).
    EXPECT_GT(t.k_omega_active_true - t.k_omega_passive_true, 0.008);
    EXPECT_NEAR(t.k_omega_passive, t.k_omega_passive_true, 0.015);
    EXPECT_NEAR(t.k_omega_active, t.k_omega_active_true, 0.015);
  }
}

TEST(CrankEstimationTrial, ActiveTorqueEstimateTracksTheRidersMuscleTorque) {
  const ActiveTorqueEstimate& a = result().active_torque;
  EXPECT_EQ(a.lut_bins, 36);
  EXPECT_GT(a.rms_true_Nm, 2.0);  // the stimulation does produce torque
  // Instantaneously the balance (5.27) misses the crank's inertia torque under the built-in
  // controller's speed ripple and the EKF's moment lag; cycle means remove most of both.
  // The inertia torque grows with the crank's inertia: correlation 0.53 and rms error 0.47 of
  // the true rms with the 0.95 kg m^2 crank (0.74 and 0.36 with 0.3 kg m^2).
  EXPECT_GT(a.correlation, 0.45);
  EXPECT_LT(a.rms_error_Nm, 0.5 * a.rms_true_Nm);
  EXPECT_GT(a.cycles, 15);
  EXPECT_LT(a.cycle_mean_error_Nm_rms, 0.15 * std::abs(a.cycle_mean_true_Nm));
}

TEST(CrankEstimationTrial, ThesisTuningOfKOmegaAlsoHoldsTestAWithinFiveDegrees) {
  // The printed R_w (k_omega variance 0.001 per step) in Test A with the sector disk.
  CrankEstimationOptions o;
  o.k_omega_random_walk_variance = -1.0;
  const CrankEstimationTest t = run_crank_estimation_test(o, 'A', true);
  std::cout << "thesis R_w, Test A, sector disk: convergence " << t.convergence_time_s << " s, max error "
            << t.angle_error_deg_max_after_convergence << " deg, rms " << t.angle_error_deg_rms_after_convergence
            << " deg\n";
  EXPECT_TRUE(t.converged);
  EXPECT_LT(t.angle_error_deg_max_after_convergence, 5.0);
}

TEST(CrankEstimationTrial, JsonCarriesTheDocumentedKeys) {
  const nlohmann::json j = to_json(result());
  ASSERT_EQ(j.at("tests").size(), 4u);
  for (const char* key : {"name", "sensors", "convergence_time_s", "angle_error_deg_max_after_convergence",
                          "angle_error_deg_rms_after_convergence", "cadence_error_rpm_rms", "k_omega_final",
                          "k_omega_true"})
    EXPECT_TRUE(j.at("tests")[0].contains(key)) << key;
  EXPECT_EQ(j.at("tests")[0].at("name"), "A");
  EXPECT_EQ(j.at("tests")[1].at("sensors"), "absolute");
  EXPECT_TRUE(j.at("active_torque").contains("rms_error_Nm"));
  EXPECT_TRUE(j.at("active_torque").contains("lut_bins"));
}

}  // namespace
}  // namespace fesctl::simulation
