#pragma once
// What a stimulator kind can deliver, from its manual (docs/devices.md): every
// limit a session, subject or pattern file sets is checked against it before a port is
// opened (DeviceSpec::check_stimulation_limits), so a file asking for more than the device
// has is refused naming its key, not discovered as a device fault during a test.
#include <string>

namespace fesctl::devices {

struct StimulatorRange {
  std::string device;           ///< "RehaStim2", for messages
  double max_current_mA = 0.0;  ///< currents 0 .. max_current_mA
  double max_pulse_width_us = 0.0;
  double max_frequency_Hz = 0.0;  ///< 1 / the shortest main period t1
  int channels = 0;               ///< channels 1 .. channels
};

/// RehaStim2 (ScienceMode2): 0-130 mA, 0-500 us, t1 >= 8 ms (125 Hz), 8 channels.
StimulatorRange sm2_stimulator_range();
/// RehaStim (ScienceMode1): 0-126 mA, 0-500 us, t1 >= 3 ms (333 Hz), 8 channels.
StimulatorRange sm1_stimulator_range();

}  // namespace fesctl::devices
