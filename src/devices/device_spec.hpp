#pragma once
// `--devices` specifications and the factory that opens the hardware drivers.
//
//   sim                      simulated devices (built by the caller from simulation/)
//   rehastim2:/dev/ttyUSB0   RehaStim2 (ScienceMode2) stimulator + the MOTOmed on it
//   rehastim1:/dev/ttyUSB0   RehaStim (ScienceMode1) stimulator (no ergometer)
//
// Optional ",key=value" options after the path: watchdog_ms (SM2), ack_timeout_ms,
// trainer=legs|arms (SM2 MOTOmed), e.g. "rehastim2:/dev/ttyUSB0,watchdog_ms=150".
#include <memory>
#include <string>

#include "devices/ergometer.hpp"
#include "devices/rehastim1_driver.hpp"
#include "devices/rehastim2_driver.hpp"
#include "devices/stimulator.hpp"

namespace fesctl::devices {

enum class DeviceKind { sim, rehastim2, rehastim1 };

struct DeviceSpec {
  DeviceKind kind = DeviceKind::sim;
  std::string port;  ///< serial port path (hardware kinds)
  Rehastim2Options rehastim2{};
  Rehastim1Options rehastim1{};
};

/// Parses a specification; throws std::invalid_argument naming the offending part.
DeviceSpec parse_device_spec(const std::string& text);
std::string to_string(const DeviceSpec& spec);

struct HardwareDevices {
  std::shared_ptr<Stimulator> stimulator;
  std::shared_ptr<Ergometer> ergometer;  ///< null when the device has none (rehastim1)
  std::shared_ptr<Rehastim2Driver> rehastim2;  ///< the shared driver (rehastim2 only)
};

/// Opens the drivers for a hardware spec (throws std::runtime_error when the port cannot
/// be opened, std::invalid_argument for "sim", which the caller builds itself).
HardwareDevices open_devices(const DeviceSpec& spec);

}  // namespace fesctl::devices
