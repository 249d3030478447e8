#include "fesctl/sessions/drop_foot/foot_devices.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/sessions/drop_foot/simulated_foot_devices.hpp"

namespace fesctl::sessions {

std::vector<devices::StimulationLimit> drop_foot_stimulation_limits(const DropFootConfig& c) {
  using Q = devices::StimulationLimit::Quantity;
  return {{"calibration.current_mA", c.calibration.current_mA, Q::current_mA},
          {"calibration.pulse_width_max_us", c.calibration.pulse_width_max_us, Q::pulse_width_us},
          {"foot.Ts_s (stimulation frequency 1/Ts)", 1.0 / c.foot.Ts_s, Q::frequency_Hz},
          {"tibialis anterior channel", 1.0, Q::channel_count}};
}

devices::ChannelListConfig drop_foot_channel_list(const DropFootConfig& c) {
  devices::ChannelListConfig l;
  l.active[0] = true;
  l.main_period_ms = c.foot.Ts_s * 1000.0;
  return l;
}

devices::DeviceSpec check_foot_devices(const DropFootConfig& config, const std::string& spec_text) {
  config.validate();
  devices::DeviceSpec spec = devices::parse_device_spec(spec_text);
  if (spec.built_by_caller()) {
    throw std::invalid_argument(
        fmt::format("--devices {}: simulated devices are built by the session", spec_text));
  }
  if (!spec.has_stimulator() || !spec.has_pitch_sensor()) {
    throw std::invalid_argument(
        fmt::format("--devices {}: the drop-foot session needs a stimulator and a foot-pitch sensor, e.g. "
                    "rehastim2:/dev/ttyUSB0+razor_imu:/dev/ttyUSB1 (or sim)",
                    spec_text));
  }
  spec.check_stimulation_limits(drop_foot_stimulation_limits(config));
  spec.check_channel_list(drop_foot_channel_list(config));
  return spec;
}

std::unique_ptr<OpenedFootDevices> open_foot_devices(const DropFootConfig& config,
                                                     const std::string& spec_text) {
  const devices::DeviceSpec spec = check_foot_devices(config, spec_text);
  auto d = std::make_unique<OpenedFootDevices>();
  d->spec = spec_text;
  d->hardware = devices::open_devices(spec);
  if (!d->hardware.stimulator || !d->hardware.pitch_sensor) {
    throw std::runtime_error(
        fmt::format("--devices {}: opening gave no stimulator or no pitch sensor", spec_text));
  }
  d->stimulator = std::make_unique<CalibratedFootStimulator>(*d->hardware.stimulator, config.calibration,
                                                             kFootFullScalePulseWidthUs);
  d->pitch = std::make_unique<NormalisedPitchInput>(*d->hardware.pitch_sensor, config.geometry.pitch_min_deg,
                                                    config.geometry.pitch_max_deg);
  d->clock = std::make_unique<runtime::SteadyClock>();
  return d;
}

}  // namespace fesctl::sessions
