// The rehastim2 kind: a RehaStim2 (ScienceMode2) and the MOTOmed on the same link.
#include <memory>

#include "fesctl/devices/channel_list_timing.hpp"
#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/rehastim2/rehastim2_check.hpp"
#include "fesctl/devices/rehastim2/rehastim2_driver.hpp"
#include "fesctl/devices/rehastim2/sm2_link_options.hpp"

namespace fesctl::devices {

DeviceKindInfo rehastim2_kind() {
  DeviceKindInfo k;
  k.name = "rehastim2";
  k.summary = "RehaStim2 (ScienceMode2) stimulator and the MOTOmed on the same link";
  k.example = "rehastim2:/dev/ttyUSB0,watchdog_ms=150";
  k.brings_stimulator = true;
  k.brings_crank = true;
  k.own_crank_note = "brings its own MOTOmed on the same link";
  k.options = sm2_link_options();
  k.validate = [](const DevicePart& p) { sm2_link_settings(p).validate(); };
  k.describe = [](const DevicePart& p) { return describe_sm2_link(sm2_link_settings(p)); };
  k.open = [](const DevicePart& p, HardwareDevices& out) {
    out.rehastim2 = std::make_shared<Rehastim2Driver>(p.port, sm2_link_settings(p));
    out.stimulator = std::make_shared<Rehastim2Stimulator>(out.rehastim2);
    out.ergometer = std::make_shared<MotomedErgometer>(out.rehastim2);
  };
  k.self_test = [](const DevicePart& p, const DeviceCheckSettings& s) {
    return check_sm2_link(p.port, sm2_link_settings(p), s);
  };
  k.check_channel_list = [](const ChannelListConfig& c) { (void)check_sm2_channel_list(c); };
  k.stimulator_range = sm2_stimulator_range();
  return k;
}

}  // namespace fesctl::devices
