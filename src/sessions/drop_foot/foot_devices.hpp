#pragma once
// The drop-foot session on real devices (`--devices STIMULATOR:PORT+razor_imu:PORT`): a
// stimulator of the device registry (rehastim2, rehastim1) on the tibialis anterior at
// 50 Hz and the calibrated current, and a foot-pitch sensor (razor_imu), behind the
// adapters of foot_calibration.hpp; the swing phases are timed (0.8 s), as in the
// seed's experiment (§3: no gait events, the PC simulates toe-off and heel strike).
//
// Everything a file and a spec can say is checked before a port opens: the spec brings a
// stimulator and a pitch sensor, the stimulator can deliver the calibrated current, the
// largest pulse width and 50 Hz (DeviceSpec::check_stimulation_limits, as the isotonic
// session does) and accepts the one-channel list (check_channel_list).
#include <memory>
#include <string>
#include <vector>

#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/device_spec.hpp"
#include "fesctl/runtime/clock.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_config.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_session.hpp"
#include "fesctl/sessions/drop_foot/foot_calibration.hpp"

namespace fesctl::sessions {

/// The limits of the file a real stimulator must deliver, named by their keys.
std::vector<devices::StimulationLimit> drop_foot_stimulation_limits(const DropFootConfig& config);

/// The one-channel list of the session (channel 1, 1/Ts).
devices::ChannelListConfig drop_foot_channel_list(const DropFootConfig& config);

/// Opened hardware and the loop's view of it.
struct OpenedFootDevices {
  devices::HardwareDevices hardware;
  std::unique_ptr<CalibratedFootStimulator> stimulator;
  std::unique_ptr<NormalisedPitchInput> pitch;
  std::unique_ptr<runtime::Clock> clock;
  std::string spec;
  FootDevices view() { return FootDevices{*stimulator, *pitch, *clock, nullptr, spec}; }
};

/// Checks `spec_text` and the file against each other (std::invalid_argument naming the
/// key or the spec, before any port is opened), then opens the ports (std::runtime_error
/// naming the port). Not for "sim" (the caller simulates the foot).
std::unique_ptr<OpenedFootDevices> open_foot_devices(const DropFootConfig& config,
                                                     const std::string& spec_text);

/// The checks alone (no port is opened); returns the parsed spec.
devices::DeviceSpec check_foot_devices(const DropFootConfig& config, const std::string& spec_text);

}  // namespace fesctl::sessions
