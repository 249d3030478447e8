#pragma once
// An open-loop run of a virtual subject: its stimulation pattern decides at the pattern's
// decision rate from the encoder angle and filtered cadence, the cyclist integrates, and
// one row is recorded per sample period (50 ms, the cadence control rate of seed 000 §4.1):
// row k holds what is measured at t_k and the pulse width applied from t_k on.
// Used by `fesctl simulate cycling` and the benchmark.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "fesctl/plants/cyclist_parameters.hpp"

namespace fesctl::plants {

/// From t_s on the trainer resistance is resistance_Nms.
struct ResistanceStep {
  double t_s = 0.0;
  double resistance_Nms = 0.0;
};
/// Parses "R" or "t0:R0,t1:R1,..." (times ascending); throws naming the bad entry.
std::vector<ResistanceStep> parse_resistance_schedule(const std::string& text);

struct CyclingRunOptions {
  double duration_s = 60.0;
  double sample_period_s = 0.05;
  std::uint64_t seed = 1;
  double start_cadence_rpm = 50.0;  ///< the run starts in motion (after a push-off)
  double start_angle_rad = 0.0;
  std::vector<ResistanceStep> resistance;  ///< empty: the subject's nominal resistance
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

struct CyclingRecord {
  std::vector<double> t_s, crank_angle_rad, cadence_rpm, true_cadence_rpm, pulse_width_us, resistance_Nms,
      active_torque_Nm, trainer_power_W;
  std::size_t size() const { return t_s.size(); }
};

/// Runs the subject with pulse width pulse_width_us(k) in sample k. The sample period must
/// be a whole number of the pattern's decision periods.
CyclingRecord simulate_cycling(const VirtualSubject& subject, const CyclingRunOptions& options,
                               const std::function<double(std::size_t)>& pulse_width_us);

/// CSV with header t_s,crank_angle_rad,cadence_rpm,true_cadence_rpm,pulse_width_us,
/// resistance,active_torque_Nm,trainer_power_W.
void write_cycling_csv(const CyclingRecord& record, std::ostream& out);

}  // namespace fesctl::plants
