#pragma once
// The emulated device kinds of `--devices`: the byte-exact emulators of this module run
// in-process on a pseudo-terminal, and the real drivers (devices/) talk to them over it,
// so a session or `devices check` exercises the whole hardware path without hardware.
//
//   emulated-rehastim2[,rider=simple|S1|S2][,seed=K]
//       a RehaStim2 + MOTOmed emulator; the rehastim2 driver opens its pty
//   emulated-rehastim1[,rider=...][,seed=K]
//       a RehaStim emulator and a RehaStim2 + MOTOmed emulator sharing one crank; the
//       drivers of rehastim1:A+motomed:B open their ptys
//
// Registered by the program (apps/fesctl/cmd_emulate.cpp) and by tests: call
// add_emulated_device_kinds() once, before specs are parsed.
#include "fesctl/devices/device_registry.hpp"

namespace fesctl::emulator {

devices::DeviceKindInfo emulated_rehastim2_kind();
devices::DeviceKindInfo emulated_rehastim1_kind();

/// Adds both kinds to `registry` (once; a second call adds nothing).
void add_emulated_device_kinds(devices::DeviceRegistry& registry);

}  // namespace fesctl::emulator
