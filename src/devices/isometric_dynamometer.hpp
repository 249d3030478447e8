#pragma once
// The dynamometer of isometric pattern finding (thesis §4.4.3, seed 000 §2.2): the crank
// is held at one angle while a single muscle group is stimulated, and the force the pedal
// exerts tangentially to the crank circle is read (on the trike: a hand-held force gauge
// against the pedal). Implemented by the virtual dynamometer on the virtual cyclist
// (simulation/virtual_dynamometer.hpp); a driver for a real gauge implements the same
// three calls.
//
// The session drives it tick by tick with the stimulator: it sends the pulses of a tick,
// then measure_for(Ts) lets the tick pass (hardware: waits and averages the gauge; the
// virtual one advances its world) and returns the mean reading over it.
#include <limits>

namespace fesctl::devices {

struct DynamometerReading {
  /// Mean tangential pedal force over the interval, N, positive in the cycling direction
  /// (gravity of the legs included: the procedure subtracts a reading at rest).
  double tangential_force_N = 0.0;
  /// The share of the muscle forces working against the cycling direction (co-activation,
  /// e.g. the quadriceps' unwanted hip flexion), N >= 0; NaN when the device cannot tell
  /// (a plain force gauge: the procedure then judges by the force alone).
  double opposing_force_N = std::numeric_limits<double>::quiet_NaN();
  double held_angle_rad = 0.0;  ///< the crank angle actually held (mean)
  bool valid = false;
};

class IsometricDynamometer {
 public:
  virtual ~IsometricDynamometer() = default;
  /// Brings the crank to `crank_angle_rad` and holds it there (hardware: the operator
  /// positions and locks the crank). Throws std::runtime_error when it cannot.
  virtual void hold_at(double crank_angle_rad) = 0;
  /// Lets dt_s pass with the crank held and returns the mean reading over it; never throws
  /// (an invalid reading has valid = false).
  virtual DynamometerReading measure_for(double dt_s) noexcept = 0;
  /// Frees the crank.
  virtual void release() noexcept = 0;
};

}  // namespace fesctl::devices
