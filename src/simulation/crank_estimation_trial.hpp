#pragma once
// The crank-estimation procedure of thesis §5.4.3-5.4.4 on the virtual motorised
// ergometer (plants/motorised_ergometer.hpp) with the rider of a subject preset:
//   Test A  the motor holds 40 rpm (isokinetic: limits wide open, cad_r = 53), the rider is
//           stimulated with the subject's pattern from 15 s to 32 s and works against it;
//   Test B  the motor only resists slightly (lb_m = 0: m_lower = -1.37 N m, the nearest the
//           device gets to the thesis's -1 N m; ub_m = 0, cad_r = 0, scm = 9: M^_s = 2.92 N m
//           of the thesis's 3 N m), the rider cycles at changing speeds (pulse-width steps,
//           test_b_pulse_widths_us);
//           the first 6 s are motor-assisted at 40 rpm, as the thesis starts the sector
//           detection (§5.4.3, §5.6.2);
// each with the sector disk (configuration 1) and with the 8-bit absolute sensor
// (configuration 2; run here under the built-in controller so the two configurations see
// the same cycling), and
//   Test P  60 s of passive cycling at 40 rpm builds the passive-torque table (5.28); the
//           stimulated cycling that follows is evaluated with (5.29) against the rider's
//           true muscle torque.
// The motor-moment counts are calibrated with the device's true constants (what the
// calibration procedure recovers, ergometer_calibration.hpp).
//
// Design/evaluation code: allocates; the EKF and the decoder inside run allocation-free.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fesctl::simulation {

struct CrankEstimationOptions {
  std::string subject = "S1";
  std::uint64_t seed = 1;
  double test_duration_s = 40.0;
  double angle_threshold_deg = 5.0;  ///< "converged": the error stays below this
  int lut_bins = 36;
  /// R_w's k_omega entry (per 5 ms step); negative: the thesis's 0.001. With 0.001 k^
  /// wanders by about +-0.05 between the six sector borders of the virtual device and the
  /// sector-disk angle error comes within 0.4 deg of the 5 deg bound (docs/ergometer.md);
  /// 1e-4 keeps the tracking of the load-dependent k_omega and a margin.
  double k_omega_random_walk_variance = 1e-4;
  double passive_duration_s = 60.0;  ///< Test P
  double active_duration_s = 30.0;   ///< stimulated cycling after Test P
  /// Test B's pulse widths from 6 s, 19 s and 29 s (3 s ramps between them): the virtual
  /// S1 then cycles at about 47, 30 and 40 rpm against the slight resistance.
  std::array<double, 3> test_b_pulse_widths_us{280.0, 270.0, 276.0};
};

struct CrankEstimationTest {
  std::string name;     ///< "A" or "B"
  std::string sensors;  ///< "sector_disk" or "absolute"
  bool converged = false;
  double convergence_time_s = 0.0;  ///< from then on |angle error| < threshold
  double angle_error_deg_max_after_convergence = 0.0;
  double angle_error_deg_rms_after_convergence = 0.0;
  double cadence_error_rpm_rms = 0.0;  ///< k^ omega^_T vs the true cadence, after convergence
  double k_omega_final = 0.0;          ///< mean of k^_omega over the last 2 s
  double k_omega_true = 0.0;           ///< mean of omega / omega_T over the last 2 s
  /// Test A: means over the passive (8-15 s) and the active (20-32 s) phase, estimated and
  /// true: the load-dependent bias of the IR compensation.
  double k_omega_passive = 0.0, k_omega_passive_true = 0.0;
  double k_omega_active = 0.0, k_omega_active_true = 0.0;
  double cadence_true_rpm_min = 0.0, cadence_true_rpm_max = 0.0;  ///< after convergence
  unsigned synchronisation_losses = 0;
};

struct ActiveTorqueEstimate {
  double rms_error_Nm = 0.0;   ///< m^_A (5.29) vs the rider's muscle torque
  double rms_true_Nm = 0.0;    ///< rms of the true muscle torque (scale of the error)
  double correlation = 0.0;
  int cycles = 0;                       ///< complete revolutions evaluated
  double cycle_mean_error_Nm_rms = 0.0; ///< per-revolution means, estimated vs true
  double cycle_mean_true_Nm = 0.0;
  int lut_bins = 0;
  double passive_torque_min_Nm = 0.0, passive_torque_max_Nm = 0.0;
};

struct CrankEstimationResult {
  std::string subject;
  std::vector<CrankEstimationTest> tests;
  ActiveTorqueEstimate active_torque;
};

/// One t_k step as the journal records it (Figs. 5.14-5.17): the device's signals, the
/// EKF's estimates and the truth. NaN where a value does not exist at this step.
struct CrankEstimationSample {
  std::string test;     ///< "A", "B" or "P"
  std::string sensors;  ///< "sector_disk" or "absolute"
  double t_s = 0.0;
  double pulse_width_us = 0.0;
  double cadence_T_measured_rpm = 0.0;    ///< omega_T* of the last serial sample
  double motor_moment_measured_Nm = 0.0;  ///< m_M^C* of the last serial sample
  double angle_measured_deg = 0.0;        ///< phi* used at this step (NaN: none)
  double angle_deg = 0.0, angle_true_deg = 0.0;
  double cadence_rpm = 0.0, cadence_true_rpm = 0.0;
  double k_omega = 0.0, k_omega_true = 0.0;
  double motor_moment_Nm = 0.0;                                ///< EKF m^_M
  double active_torque_Nm = 0.0, active_torque_true_Nm = 0.0;  ///< Test P's stimulated part (5.29)
};
using CrankEstimationObserver = std::function<void(const CrankEstimationSample&)>;

/// on_sample (optional) sees every t_k step as it runs (the journals).
CrankEstimationTest run_crank_estimation_test(const CrankEstimationOptions& options, char test,
                                              bool sector_disk,
                                              const CrankEstimationObserver& on_sample = {});
ActiveTorqueEstimate run_active_torque_estimation(const CrankEstimationOptions& options,
                                                  const CrankEstimationObserver& on_sample = {});
/// Tests A and B in both configurations, then Test P with the active-torque estimate.
CrankEstimationResult run_crank_estimation(const CrankEstimationOptions& options,
                                           const CrankEstimationObserver& on_sample = {});

nlohmann::json to_json(const CrankEstimationResult& result);

}  // namespace fesctl::simulation
