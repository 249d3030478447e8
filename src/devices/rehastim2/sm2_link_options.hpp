#pragma once
// The `--devices` options of a ScienceMode2 link, shared by the kinds that run one
// (rehastim2, motomed, the emulated RehaStim2): watchdog_ms, ack_timeout_ms, trainer.
#include <string>
#include <vector>

#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/rehastim2/rehastim2_driver.hpp"

namespace fesctl::devices {

std::vector<DeviceOptionInfo> sm2_link_options();
/// The driver options a part's options give (the registry has checked their form).
Rehastim2Options sm2_link_settings(const DevicePart& part);
/// "watchdog 200 ms, ack timeout 100 ms, trainer legs"
std::string describe_sm2_link(const Rehastim2Options& link);

}  // namespace fesctl::devices
