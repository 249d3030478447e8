#pragma once
// The self-test behind `fesctl devices check` for a streaming input device (the Razor IMU,
// the Arduino dial): open the port, then wait up to `wait_s` for samples. It never
// delivers current (there is no stimulator in the part). Device problems are failed steps.
#include <functional>
#include <memory>
#include <string>

#include "fesctl/devices/device_check.hpp"

namespace fesctl::devices {

/// What one poll of an opened input device says.
struct InputPoll {
  bool valid = false;
  double value = 0.0;  ///< the reading (pitch in degrees, dial fraction)
  unsigned long samples = 0;
};

/// `open` opens the device (throws std::runtime_error naming the port) and returns the
/// poll of the opened device; the test polls it every 20 ms until a valid sample or `wait_s`.
DeviceCheckReport check_input_stream(const std::string& part_text, const std::string& port,
                                     const std::string& protocol, const std::string& unit,
                                     const std::function<std::function<InputPoll()>()>& open,
                                     double wait_s = 1.0);

}  // namespace fesctl::devices
