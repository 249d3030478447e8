#pragma once
// The ScienceMode2 self-test (device_check.hpp): handshake, GetStimulationMode, a
// one-channel zero-current channel list started/updated/stopped, mode queries. Also the
// test of a MOTOmed link: it is the same RehaStim2 link.
#include <string>

#include "fesctl/devices/device_check.hpp"
#include "fesctl/devices/rehastim2/rehastim2_driver.hpp"

namespace fesctl::devices {

DeviceCheckReport check_sm2_link(const std::string& port, const Rehastim2Options& link,
                                 const DeviceCheckSettings& settings);

}  // namespace fesctl::devices
