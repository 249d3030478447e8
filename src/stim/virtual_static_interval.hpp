#pragma once
// The "virtual" static stimulation interval of each crank cycle (thesis §4.6.2, Fig. 4.19):
// the pattern rotates the static interval against the cycling direction by T_L omega
// (4.4), and pulses are only decided at the sampled crank angles, so the angles of the
// first and last pulse of a cycle, phi~_start(j) and phi~_stop(j), reversed through (4.4),
//
//   phi^_start,static(j) = phi~_start(j) + T_L omega^(j, phi~_start(j))
//   phi^_stop,static(j)  = phi~_stop(j)  + T_L omega^(j, phi~_stop(j)),
//
// give the interval over which the muscle's force approximately acts in that cycle, to be
// compared with the specified static interval (it starts later and stops earlier).
#include <span>
#include <vector>

namespace fesctl::stim {

struct VirtualStaticInterval {
  double first_pulse_t_s = 0.0;
  double last_pulse_t_s = 0.0;
  int pulses = 0;
  /// phi^_static of the first / last pulse, unwrapped to within pi of the specified
  /// start / stop angle (so that an interval through zero stays continuous).
  double start_rad = 0.0;
  double stop_rad = 0.0;
  /// stop_rad - start_rad taken in the cycling direction ([0, 2 pi) wrapped).
  double length_rad = 0.0;
};

/// One entry per burst of consecutive samples with pulse_width_us > 0 (one burst per
/// crank cycle of a channel); bursts touching the first or the last sample are left out
/// (the record cut them). cadence_rpm is the measured cadence at each sample (omega^).
/// Throws std::invalid_argument for differing sizes, a negative or non-finite latency, or
/// non-finite samples.
std::vector<VirtualStaticInterval> virtual_static_intervals(std::span<const double> t_s,
                                                            std::span<const double> angle_rad,
                                                            std::span<const double> cadence_rpm,
                                                            std::span<const double> pulse_width_us,
                                                            double latency_s, double specified_start_rad,
                                                            double specified_stop_rad);

}  // namespace fesctl::stim
