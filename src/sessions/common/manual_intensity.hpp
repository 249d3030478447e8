#pragma once
// The manual intensity of the sessions that stimulate at a level the clinician sets by hand
// (seed 000 §2.1: "die Stimulationsintensität wird manuell ... eingestellt"; thesis §5.6):
// the ergometer-isokinetic and ergometer-isotonic sessions. The rig asks a ManualIntensity
// for the pulse width at each tick; the file's constant pulse width is one (a dial held
// still), a dial device (`--devices sim+arduino_dial:PORT`, devices/input_devices.hpp) is
// the other. A dial gives a fraction of full_scale_us, clamped to [0, 1] here; the rig and
// the pattern's channel limits clamp the pulse width again (safety layer).
// pulse_width_us() allocates and throws nothing.
#include <memory>
#include <string>

#include "fesctl/devices/device_spec.hpp"
#include "fesctl/devices/ergometer.hpp"
#include "fesctl/runtime/step_schedule.hpp"

namespace fesctl::sessions {

class ManualIntensity {
 public:
  virtual ~ManualIntensity() = default;
  virtual double pulse_width_us(double t_s) const noexcept = 0;
};

/// The file's pulse width over time (the dial held at the configured setting).
class ScheduledIntensity final : public ManualIntensity {
 public:
  explicit ScheduledIntensity(const runtime::StepSchedule& schedule) : schedule_(schedule) {}
  double pulse_width_us(double t_s) const noexcept override { return schedule_.value_at(t_s); }

 private:
  const runtime::StepSchedule& schedule_;
};

/// A dial: clamp(dial, 0, 1) * full_scale_us from start_s on (0 before, e.g. during the
/// passive phase); a non-finite reading is 0.
class DialIntensity final : public ManualIntensity {
 public:
  /// Throws std::invalid_argument for full_scale_us <= 0 or non-finite.
  DialIntensity(const devices::IntensityDial& dial, double full_scale_us, double start_s = 0.0);
  double pulse_width_us(double t_s) const noexcept override;

 private:
  const devices::IntensityDial& dial_;
  double full_scale_us_;
  double start_s_;
};

/// The dial a `--devices` spec brings ("sim+arduino_dial:/dev/ttyACM0"), opened; null when
/// it brings none. Throws std::invalid_argument when the other parts are not exactly "sim"
/// (these sessions run on the virtual ergometer), std::runtime_error naming the dial's port.
std::shared_ptr<devices::IntensityDial> open_session_dial(const std::string& spec_text,
                                                          const std::string& session);

}  // namespace fesctl::sessions
