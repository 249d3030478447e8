#pragma once
// One crank model for two emulated devices, each run by its own EmulatorRunner thread:
// the RehaStim (ScienceMode1) device delivers the pulses, the RehaStim2 + MOTOmed device
// reports the crank (ActualValues) and sets gear and motor. Every call takes the model's
// own mutex (priority inheritance: both runner threads are SCHED_FIFO when permitted), so
// the two threads never touch the model at once.
//
// advance_to(t) ignores a t not after the model's time, so the two devices must stamp
// their calls on one clock: give both runners the same epoch (emulator_runner.hpp). A
// pulse delivered while the other thread has already advanced the model a little further
// acts from the model's time -- an error of at most one runner iteration (~1 ms).
#include <memory>

#include "fesctl/base/pi_mutex.hpp"
#include "fesctl/emulator/crank_model.hpp"

namespace fesctl::emulator {

class SharedCrankModel final : public CrankModel {
 public:
  /// Takes the model; throws std::invalid_argument when it is null.
  explicit SharedCrankModel(std::unique_ptr<CrankModel> model);
  void advance_to(double t_s) override;
  void deliver(int channel, const devices::ChannelPulse& pulse) override;
  void set_gear(int gear) override;
  void set_passive(bool passive, double speed_rpm) override;
  double angle_deg() const override;
  double speed_rpm() const override;
  double torque_Nm() const override;
  double total_charge_uC() const override;

 private:
  std::unique_ptr<CrankModel> model_;
  mutable base::PiMutex mutex_;
};

}  // namespace fesctl::emulator
