// The rehastim1 kind: a RehaStim (ScienceMode1) stimulator; it has no crank, a MOTOmed
// link joins it with '+'.
#include <memory>

#include <fmt/format.h>

#include "fesctl/devices/channel_list_timing.hpp"
#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/rehastim1/rehastim1_check.hpp"
#include "fesctl/devices/rehastim1/rehastim1_driver.hpp"

namespace fesctl::devices {
namespace {

Rehastim1Options rehastim1_settings(const DevicePart& p) {
  Rehastim1Options o;
  o.ack_timeout_ms = p.number("ack_timeout_ms");
  return o;
}

}  // namespace

DeviceKindInfo rehastim1_kind() {
  DeviceKindInfo k;
  k.name = "rehastim1";
  k.summary = "RehaStim (ScienceMode1) stimulator; no crank: join a MOTOmed link with +motomed:PORT";
  k.example = "rehastim1:/dev/ttyUSB0,ack_timeout_ms=150+motomed:/dev/ttyUSB1";
  k.brings_stimulator = true;
  k.options = {{"ack_timeout_ms", "wait for an acknowledgement, ms", {},
                fmt::format("{}", Rehastim1Options{}.ack_timeout_ms)}};
  k.validate = [](const DevicePart& p) { rehastim1_settings(p).validate(); };
  k.describe = [](const DevicePart& p) {
    return fmt::format("RehaStim ack timeout {} ms", rehastim1_settings(p).ack_timeout_ms);
  };
  k.open = [](const DevicePart& p, HardwareDevices& out) {
    out.stimulator = std::make_shared<Rehastim1Stimulator>(p.port, rehastim1_settings(p));
  };
  k.self_test = [](const DevicePart& p, const DeviceCheckSettings& s) {
    return check_sm1_stimulator(p.port, rehastim1_settings(p), s);
  };
  // (5.30)-(5.31), as Rehastim1Stimulator::start() will check them
  k.check_channel_list = [](const ChannelListConfig& c) { (void)check_sm1_channel_list(c); };
  k.stimulator_range = sm1_stimulator_range();
  return k;
}

}  // namespace fesctl::devices
