// The sim kind: the simulated stimulator and ergometer driving a virtual patient. They
// live in simulation/ (above devices/), so the caller builds them (the session rig, from
// its subject and seed); the registry knows the word, what it brings, and that it has no
// hardware to test.
#include "fesctl/devices/device_kind.hpp"

namespace fesctl::devices {

DeviceKindInfo sim_kind() {
  DeviceKindInfo k;
  k.name = "sim";
  k.summary = "simulated stimulator and ergometer on a virtual patient (built from simulation/)";
  k.example = "sim";
  k.takes_port = false;
  k.brings_stimulator = true;
  k.brings_crank = true;
  k.own_crank_note = "simulates its own crank";
  k.describe = [](const DevicePart&) { return std::string("virtual patient"); };
  return k;
}

}  // namespace fesctl::devices
