// The device kinds of devices/, one folder each, registered here by name: adding a kind
// is its folder plus one line in each list below (CONTRIBUTING.md, "Adding a device kind").
// An explicit list, not static registrars: the linker would drop an unreferenced kind's
// object file from the static library, registrar and all.
#include "fesctl/devices/device_registry.hpp"

namespace fesctl::devices {

DeviceKindInfo sim_kind();        // sim/sim_kind.cpp
DeviceKindInfo rehastim2_kind();  // rehastim2/rehastim2_kind.cpp
DeviceKindInfo rehastim1_kind();  // rehastim1/rehastim1_kind.cpp
DeviceKindInfo motomed_kind();    // motomed/motomed_kind.cpp
DeviceKindInfo razor_imu_kind();  // razor_imu/razor_imu_kind.cpp
DeviceKindInfo arduino_dial_kind();  // arduino_dial/arduino_dial_kind.cpp

std::vector<DeviceKindInfo> builtin_device_kinds() {
  std::vector<DeviceKindInfo> kinds;
  kinds.push_back(sim_kind());
  kinds.push_back(rehastim2_kind());
  kinds.push_back(rehastim1_kind());
  kinds.push_back(motomed_kind());
  kinds.push_back(razor_imu_kind());
  kinds.push_back(arduino_dial_kind());
  return kinds;
}

}  // namespace fesctl::devices
