#pragma once
// The calibration step of Seel/Schauer/Raisch 2013 §3 and the devices it makes of real
// hardware. Before the experiment the operator finds by hand the smallest pulse width that
// gives a contraction and the largest the subject tolerates (at 20 mA, 50 Hz), and the
// smallest and largest foot pitch; the session then works in the normalised pulse width
// u in [0, 1] and the normalised angle y in [0, 1] (§3: "auf diesen Bereich skaliert"):
//
//   pulse width = pw_min + u (pw_max - pw_min)   (u = 0: no pulse)
//   y           = (pitch - pitch_min) / (pitch_max - pitch_min)
//
// The loop of foot_rig.hpp speaks u * kFootFullScalePulseWidthUs and reads y in angle_rad,
// as with the simulated devices; the two adapters below translate for a real stimulator
// and a real pitch sensor, so the loop and the learner are the same code on both.
// Real-time contract: update() and read() allocate and throw nothing.
#include <array>
#include <span>

#include "fesctl/config/option.hpp"
#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/input_devices.hpp"
#include "fesctl/devices/stimulator.hpp"

namespace fesctl::sessions {

struct FootCalibration {
  double current_mA = 20.0;           ///< fixed amplitude (§3)
  double pulse_width_min_us = 20.0;   ///< smallest pulse width with a contraction (found by hand)
  double pulse_width_max_us = 300.0;  ///< largest tolerated (found by hand)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(current_mA)
                 .above(0)
                 .at_most(130)
                 .in_unit("mA")
                 .doc("fixed pulse amplitude on the tibialis anterior (§3: 20 mA)"));
    a->Visit(FESCTL_NVP(pulse_width_min_us)
                 .at_least(0)
                 .at_most(1000)
                 .in_unit("us")
                 .doc("u = 0+: smallest pulse width that gives a contraction, found by hand (§3)"));
    a->Visit(
        FESCTL_NVP(pulse_width_max_us)
            .above(0)
            .at_most(1000)
            .in_unit("us")
            .doc(
                "u = 1: largest pulse width the subject tolerates, found by hand; above pulse_width_min_us"));
  }
};

/// A real stimulator seen by the foot rig: channel 0's pulse width u * full_scale_us
/// becomes pw_min + u (pw_max - pw_min) at the calibrated current; u <= 0 sends no pulse.
class CalibratedFootStimulator final : public devices::Stimulator {
 public:
  CalibratedFootStimulator(devices::Stimulator& device, const FootCalibration& calibration,
                           double full_scale_us);
  void start(const devices::ChannelListConfig& config) override { device_.start(config); }
  void update(std::span<const devices::ChannelPulse> pulses) noexcept override;
  void stop() noexcept override { device_.stop(); }
  devices::StimulatorStatus status() const noexcept override { return device_.status(); }
  double delivery_latency_s(const devices::ChannelListConfig& config) const noexcept override {
    return device_.delivery_latency_s(config);
  }
  /// The pulse width sent for normalised u (0 for u <= 0).
  double pulse_width_us(double u) const noexcept;

 private:
  devices::Stimulator& device_;
  FootCalibration calibration_;
  double full_scale_us_;
  std::array<devices::ChannelPulse, 8> out_{};
};

/// A real pitch sensor seen by the foot rig: the normalised angle y in angle_rad, the
/// sensor's validity and sequence passed on (the supervisor's stale check), cadence 0.
class NormalisedPitchInput final : public devices::Ergometer {
 public:
  /// Throws std::invalid_argument unless pitch_max_deg > pitch_min_deg.
  NormalisedPitchInput(devices::PitchSensor& sensor, double pitch_min_deg, double pitch_max_deg);
  devices::CrankSample read() noexcept override;
  void set_resistance(double) noexcept override {}
  void set_mode(devices::ErgometerMode) noexcept override {}
  void set_motor_cadence_rpm(double) noexcept override {}
  bool faulted() const noexcept override { return sensor_.faulted(); }

 private:
  devices::PitchSensor& sensor_;
  double pitch_min_deg_;
  double span_deg_;
};

}  // namespace fesctl::sessions
