#pragma once
// The recorded signals of one trial of a cycling session (an experiment on the rig: Test
// PRBS, CT, DR, ...) and how the trial ended.
#include <string>
#include <vector>

#include "fesctl/runtime/cadence_loop.hpp"

namespace fesctl::sessions {

/// The recorded signals of one trial (copied out of the recorder) and how it ended.
struct TrialRecord {
  std::string name;  ///< e.g. "prbs", "ct", "dr", "ct_without_sd", "dr_without_sd"
  runtime::LoopResult loop;
  std::vector<double> t_s, angle_rad, cadence_rpm, reference_rpm, pulse_width_us, resistance;
  std::string csv_path, mat_path;
  double wall_time_s = 0.0;  ///< how long the trial took to run (simulation speed)
  /// Rows the recorder could not take because its ring was full (missing from the logs).
  std::size_t log_rows_dropped = 0;
  /// Hardware: how long the ergometer's motor took to bring the crank to the initial
  /// cadence before the trial (CyclingRig::spin_up), and whether it got there.
  double spin_up_s = 0.0;
  bool spun_up = true;
};

}  // namespace fesctl::sessions
