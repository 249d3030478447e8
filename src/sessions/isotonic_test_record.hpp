#pragma once
// The recorded signals of one test of a session and how the test ended.
#include <string>
#include <vector>

#include "fesctl/runtime/cadence_loop.hpp"

namespace fesctl::sessions {

/// The recorded signals of one test (copied out of the recorder) and how it ended.
struct TestRecord {
  std::string name;  ///< "prbs", "ct", "dr", "ct_without_sd", "dr_without_sd"
  runtime::LoopResult loop;
  std::vector<double> t_s, angle_rad, cadence_rpm, reference_rpm, pulse_width_us, resistance;
  std::string csv_path, mat_path;
  double wall_time_s = 0.0;  ///< how long the test took to run (simulation speed)
  /// Hardware: how long the ergometer's motor took to bring the crank to the initial
  /// cadence before the test (IsotonicRig::spin_up), and whether it got there.
  double spin_up_s = 0.0;
  bool spun_up = true;
};

}  // namespace fesctl::sessions
