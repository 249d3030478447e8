#pragma once
// The MOTOmed through a RehaStim2 link whose stimulator is never started: besides the
// MOTOmed's own faults, a fault the link latched (port vanished, unanswered command,
// UnknownCommand) must stop the session, since nobody looks at that stimulator's status.
#include <memory>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/rehastim2/rehastim2_driver.hpp"

namespace fesctl::devices {

class MotomedLinkErgometer final : public Ergometer {
 public:
  explicit MotomedLinkErgometer(std::shared_ptr<Rehastim2Driver> driver)
      : driver_(driver), motomed_(std::move(driver)) {}
  CrankSample read() noexcept override { return motomed_.read(); }
  double sample_age_s() const noexcept override { return motomed_.sample_age_s(); }
  void set_resistance(double level) noexcept override { motomed_.set_resistance(level); }
  void set_mode(ErgometerMode mode) noexcept override { motomed_.set_mode(mode); }
  void set_motor_cadence_rpm(double rpm) noexcept override { motomed_.set_motor_cadence_rpm(rpm); }
  bool faulted() const noexcept override {
    return motomed_.faulted() || driver_->status().fault != StimulatorFault::none;
  }

 private:
  std::shared_ptr<Rehastim2Driver> driver_;
  MotomedErgometer motomed_;
};

}  // namespace fesctl::devices
