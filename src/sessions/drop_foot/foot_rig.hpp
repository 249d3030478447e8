#pragma once
// The rig of the drop-foot session: every stride (one ILC pass, Seel/Schauer/Raisch 2013
// §3) is one run of the runtime loop of the cycling sessions -- the loop's tick at the
// stimulation rate (50 Hz), the safety supervisor's limits and stop path, the recorder --
// on a stimulator (one channel, tibialis anterior) and a foot-pitch sensor. The loop code
// is the same whether they are simulated_foot_devices.hpp or hardware.
//
// The identification profiles (§4) run through it the same way (foot_commands.hpp).
#include <span>
#include <vector>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/runtime/cadence_loop.hpp"
#include "fesctl/runtime/loop_interfaces.hpp"
#include "fesctl/runtime/safety_supervisor.hpp"
#include "fesctl/runtime/signal_recorder.hpp"
#include "fesctl/runtime/step_schedule.hpp"

namespace fesctl::sessions {

struct FootRigSettings {
  double Ts_s = 0.02;         ///< stimulation period (50 Hz, §3)
  double current_mA = 30.0;   ///< tibialis anterior current, pulse width modulated
  runtime::SafetyLimits safety;
};

class FootRig {
 public:
  /// Devices are kept by reference (they outlive the rig). Throws std::invalid_argument
  /// naming the offending value.
  FootRig(devices::Stimulator& stimulator, devices::Ergometer& pitch_sensor, runtime::Clock& clock,
          const FootRigSettings& settings);
  /// One stride of `periods` stimulation periods (ticks 0 .. periods) through the loop
  /// with a fresh supervisor; every tick is recorded when
  /// recorder != nullptr. Throws std::runtime_error naming the reason when the supervisor
  /// stopped the stride before its end.
  runtime::LoopResult run_stride(runtime::IntensityCommand& command, int periods,
                                 runtime::SignalRecorder* recorder);

 private:
  class TibialisPattern final : public runtime::PulsePattern {
   public:
    explicit TibialisPattern(double current_mA) : current_mA_(current_mA) {}
    void decide(double, double, double pulse_width_us,
                std::span<devices::ChannelPulse> pulses) noexcept override;

   private:
    double current_mA_;
  };
  FootRigSettings settings_;
  TibialisPattern pattern_;
  runtime::CadenceLoop loop_;
  devices::ChannelListConfig channel_config_;
  std::vector<double> currents_mA_;
  runtime::StepSchedule no_reference_;
  runtime::StepSchedule no_resistance_;
};

}  // namespace fesctl::sessions
