#pragma once
// The ScienceMode1 self-test (device_check.hpp; no handshake or queries exist):
// channel-list init, zero-current updates, stop, each acknowledged.
#include <string>

#include "fesctl/devices/device_check.hpp"
#include "fesctl/devices/rehastim1/rehastim1_driver.hpp"

namespace fesctl::devices {

DeviceCheckReport check_sm1_stimulator(const std::string& port, const Rehastim1Options& options,
                                       const DeviceCheckSettings& settings);

}  // namespace fesctl::devices
