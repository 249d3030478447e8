#pragma once
// The open-loop experiments of seed 003 §2.1 on the virtual knee: the static pulse-width ramp
// (choose the current, read the static curve, pick the operating point) and the PRBS test
// at the operating point whose record feeds the ARX identification (na = 2, nb = 0, nk = 2).
// Samples follow the loop's order: y(k) is read at t = k Ts, then u(k) is applied for Ts.
#include <span>
#include <vector>

#include "fesctl/plants/knee_model.hpp"

namespace fesctl::plants {

struct KneeRecord {
  double Ts_s = 0.1;
  std::vector<double> pulse_width_us;      ///< u(k), as delivered (saturated)
  std::vector<double> external_moment_Nm;  ///< disturbance held over sample k
  std::vector<double> angle;               ///< y(k), goniometer Theta at t = k Ts
};

/// Runs pulse_width_us (and, where given, external_moment_Nm of the same length) open loop.
KneeRecord run_knee_open_loop(VirtualKnee& knee, std::span<const double> pulse_width_us,
                              std::span<const double> external_moment_Nm = {});

/// §2.1 static experiment: a ramp 0 .. max_pulse_width_us over duration_s.
KneeRecord run_knee_ramp(VirtualKnee& knee, double duration_s = 60.0);

/// The operating point taken from a ramp: the first pulse width at which the measured angle
/// reaches `angle` (Theta^s, u^s). Throws std::invalid_argument naming the angle when the ramp
/// never reaches it.
struct KneeOperatingPoint {
  double angle = 0.0;
  double pulse_width_us = 0.0;
};
KneeOperatingPoint knee_operating_point_from_ramp(const KneeRecord& ramp, double angle);

/// §2.1 identification experiment: the knee settles at u^s for settle_s, then the PRBS
/// pulse widths (e.g. u^s +- 20 us, about 40 s) are applied. Returns the PRBS part only.
KneeRecord run_knee_prbs(VirtualKnee& knee, double operating_pulse_width_us,
                         std::span<const double> prbs_pulse_width_us, double settle_s = 5.0);

}  // namespace fesctl::plants
