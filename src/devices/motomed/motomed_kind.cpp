// The motomed kind: a MOTOmed reached through a RehaStim2's ScienceMode2 link whose
// stimulator is never started. Alone it parses and opens (a session refuses it: no
// stimulator); joined to a RehaStim it is the session's crank.
#include <memory>

#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/motomed/motomed_link_ergometer.hpp"
#include "fesctl/devices/rehastim2/rehastim2_check.hpp"
#include "fesctl/devices/rehastim2/sm2_link_options.hpp"

namespace fesctl::devices {

DeviceKindInfo motomed_kind() {
  DeviceKindInfo k;
  k.name = "motomed";
  k.summary = "MOTOmed through a RehaStim2's ScienceMode2 link (its stimulator unused): the crank";
  k.example = "motomed:/dev/ttyUSB1,trainer=arms";
  k.brings_crank = true;
  k.own_crank_note = "is a crank device already";
  k.options = sm2_link_options();
  k.validate = [](const DevicePart& p) { sm2_link_settings(p).validate(); };
  k.describe = [](const DevicePart& p) { return "MOTOmed link " + describe_sm2_link(sm2_link_settings(p)); };
  k.open = [](const DevicePart& p, HardwareDevices& out) {
    out.rehastim2 = std::make_shared<Rehastim2Driver>(p.port, sm2_link_settings(p));
    out.ergometer = std::make_shared<MotomedLinkErgometer>(out.rehastim2);
  };
  // the link is a RehaStim2's: its zero-current self-test is the ScienceMode2 one
  k.self_test = [](const DevicePart& p, const DeviceCheckSettings& s) {
    return check_sm2_link(p.port, sm2_link_settings(p), s);
  };
  return k;
}

}  // namespace fesctl::devices
