#pragma once
// What the loop asks of the rest of the system at run time (seed 000 Bild 3 / thesis
// Fig. 4.10): an intensity command w(k) at the controller rate (open-loop test signal,
// the clinician's dial, or the cadence controller) and a stimulation pattern that turns
// the uniform pulse width into per-channel pulses from crank angle and cadence at the
// stimulation rate. Both are called from the real-time path: noexcept, no allocation.
#include <span>
#include <vector>

#include "fesctl/devices/stimulator.hpp"

namespace fesctl::runtime {

struct CommandInputs {
  double t_s = 0.0;            ///< time since the start of the test
  double reference_rpm = 0.0;  ///< r(k)
  double cadence_rpm = 0.0;    ///< v(k), measured
  double dial = 0.0;           ///< manual intensity 0..1 (0 without a dial)
};

class IntensityCommand {
 public:
  virtual ~IntensityCommand() = default;
  /// The uniform pulse width w(k) wanted for the coming controller period.
  virtual double pulse_width_us(const CommandInputs& in) noexcept = 0;
  /// The pulse width actually applied after the supervisor's limits (anti-windup input).
  virtual void applied(double /*pulse_width_us*/) noexcept {}
};

class PulsePattern {
 public:
  virtual ~PulsePattern() = default;
  /// Fills pulses[ch] for every channel from the crank state and the uniform pulse width.
  virtual void decide(double angle_rad, double cadence_rpm, double pulse_width_us,
                      std::span<devices::ChannelPulse> pulses) noexcept = 0;
};

/// Open loop: a precomputed sequence, one value per controller period (a PRBS for Test
/// PRBS); holds the last value after the end.
class SequenceCommand final : public IntensityCommand {
 public:
  SequenceCommand(std::vector<double> pulse_width_us, double controller_period_s);
  double pulse_width_us(const CommandInputs& in) noexcept override;

 private:
  std::vector<double> w_us_;
  double period_s_;
};

/// The clinician's dial: w = dial * full_scale_us.
class ManualDialCommand final : public IntensityCommand {
 public:
  explicit ManualDialCommand(double full_scale_us) : full_scale_us_(full_scale_us) {}
  double pulse_width_us(const CommandInputs& in) noexcept override {
    return in.dial * full_scale_us_;
  }

 private:
  double full_scale_us_;
};

}  // namespace fesctl::runtime
