#pragma once
// Closed-loop runs of seed 003 §3 on the virtual knee: an RST controller (control::Rst, with
// its anti-windup and pulse-width limits) closes the loop from the goniometer angle to the
// pulse width at Ts = 100 ms, with optional pushes/lifts of the shank. The controller comes
// from the design module (a session designs it from the identified model); this file only
// runs the loop and measures the result.
#include <functional>
#include <span>
#include <vector>

#include "fesctl/control/rst.hpp"
#include "fesctl/plants/knee_model.hpp"

namespace fesctl::simulation {

struct KneeLoopRecord {
  double Ts_s = 0.1;
  std::vector<double> reference;           ///< r(k)
  std::vector<double> angle;               ///< y(k), goniometer Theta
  std::vector<double> pulse_width_us;      ///< u(k) delivered
  std::vector<double> external_moment_Nm;  ///< disturbance over sample k
  long saturated_samples = 0;              ///< samples with the controller output at a limit
};

/// Settles the knee at the equilibrium of reference[0] (fitness as it is), resets the
/// controller bumplessly there and runs the loop over the reference. Throws
/// std::invalid_argument when the lengths differ or reference[0] cannot be held.
/// after_sample, when given, sees the record after each sample (a session journals the run
/// as it goes).
KneeLoopRecord run_knee_closed_loop(plants::VirtualKnee& knee, control::Rst& controller,
                                    std::span<const double> reference,
                                    std::span<const double> external_moment_Nm = {},
                                    const std::function<void(const KneeLoopRecord&)>& after_sample = {});

/// Oscillation of the angle over [begin_s, end_s): peak-to-peak, and the ratio of the
/// second half's peak-to-peak to the first half's (> 1: growing).
struct KneeOscillation {
  double peak_to_peak = 0.0;
  double growth = 0.0;
  double rms_error = 0.0;  ///< RMS of r - y over the window
};
KneeOscillation knee_oscillation(const KneeLoopRecord& record, double begin_s, double end_s);

}  // namespace fesctl::simulation
