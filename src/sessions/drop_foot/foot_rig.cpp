#include "fesctl/sessions/drop_foot/foot_rig.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::sessions {

void FootRig::TibialisPattern::decide(double, double, double pulse_width_us,
                                      std::span<devices::ChannelPulse> pulses) noexcept {
  for (devices::ChannelPulse& p : pulses) p = {};
  if (!pulses.empty()) pulses[0] = {current_mA_, pulse_width_us, devices::PulseMode::single};
}

FootRig::FootRig(devices::Stimulator& stimulator, devices::Ergometer& pitch_sensor, runtime::Clock& clock,
                 const FootRigSettings& settings)
    : settings_(settings),
      pattern_(settings.current_mA),
      loop_(runtime::LoopDevices{stimulator, pitch_sensor, nullptr}, clock, pattern_,
            [&] {
              runtime::LoopOptions o;
              o.stim_period_s = settings.Ts_s;
              o.controller_every = 1;
              o.channel_count = 1;
              return o;
            }()) {
  settings_.safety.validate();
  channel_config_.active[0] = true;
  channel_config_.main_period_ms = settings.Ts_s * 1000.0;
  currents_mA_.assign(1, settings.current_mA);
  // before any stimulation: frequency and current limits
  runtime::SafetySupervisor(settings_.safety).check_configuration(channel_config_, currents_mA_);
}

runtime::LoopResult FootRig::run_stride(runtime::IntensityCommand& command, int periods,
                                        runtime::SignalRecorder* recorder) {
  runtime::SafetySupervisor supervisor(settings_.safety);
  runtime::TrialProgram program{command, no_reference_, no_resistance_,
                                periods * settings_.Ts_s};
  runtime::LoopResult result = loop_.run(program, supervisor, channel_config_, currents_mA_, recorder);
  if (!result.completed()) {
    throw std::runtime_error(fmt::format("drop-foot stride stopped by the supervisor at {} s: {}",
                                         result.stop_time_s, runtime::to_string(result.stop_reason)));
  }
  return result;
}

}  // namespace fesctl::sessions
