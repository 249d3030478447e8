#pragma once
// `--devices` specifications and the factory that opens the hardware drivers.
//
//   sim                      simulated devices (built by the caller from simulation/)
//   rehastim2:/dev/ttyUSB0   RehaStim2 (ScienceMode2) stimulator + the MOTOmed on it
//   rehastim1:/dev/ttyUSB0   RehaStim (ScienceMode1) stimulator (no ergometer)
//   rehastim1:/dev/ttyUSB0+motomed:/dev/ttyUSB1
//                            stimulation from the RehaStim (ScienceMode1); crank sample,
//                            resistance and mode from a MOTOmed reached through a RehaStim2's
//                            ScienceMode2 link on the second port. That RehaStim2's
//                            stimulator is never started (its driver serves the MOTOmed only).
//   motomed:/dev/ttyUSB1     the MOTOmed link alone (parses and opens; a session refuses it:
//                            it has no stimulator)
//
// Optional ",key=value" options after each path: watchdog_ms (SM2 link), ack_timeout_ms,
// trainer=legs|arms (MOTOmed), e.g. "rehastim2:/dev/ttyUSB0,watchdog_ms=150" or
// "rehastim1:/dev/ttyUSB0,ack_timeout_ms=150+motomed:/dev/ttyUSB1,trainer=arms".
// "rehastim2:P+motomed:Q" is refused: the RehaStim2 brings its own MOTOmed (one SM2 link
// serves both), a second one would be a second crank for the same rider.
// A '+' splits the text only where a device name and ':' follow it, so a '+' inside a
// port path stays part of the path.
#include <memory>
#include <optional>
#include <string>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/rehastim1_driver.hpp"
#include "fesctl/devices/rehastim2_driver.hpp"
#include "fesctl/devices/stimulator.hpp"

namespace fesctl::devices {

enum class DeviceKind { sim, rehastim2, rehastim1, motomed };

/// The MOTOmed reached through a RehaStim2's ScienceMode2 link (stimulator unused).
struct MotomedLinkSpec {
  std::string port;
  Rehastim2Options rehastim2{};
};

struct DeviceSpec {
  DeviceKind kind = DeviceKind::sim;
  std::string port;  ///< serial port path (hardware kinds; for kind motomed the link's port)
  Rehastim2Options rehastim2{};  ///< rehastim2, and kind motomed
  Rehastim1Options rehastim1{};
  /// "+motomed:PORT": the crank device joined to a rehastim1 stimulator.
  std::optional<MotomedLinkSpec> motomed;

  /// Has a stimulator (sim, rehastim2, rehastim1).
  bool has_stimulator() const noexcept { return kind != DeviceKind::motomed; }
  /// Has a crank sensor / trainer (sim, rehastim2, motomed, rehastim1+motomed).
  bool has_crank() const noexcept { return kind != DeviceKind::rehastim1 || motomed.has_value(); }
};

/// Parses a specification; throws std::invalid_argument naming the offending part.
DeviceSpec parse_device_spec(const std::string& text);
/// The canonical text: parse_device_spec(to_string(s)) gives s back (options that differ
/// from their defaults are written out).
std::string to_string(const DeviceSpec& spec);

struct HardwareDevices {
  std::shared_ptr<Stimulator> stimulator;  ///< null for kind motomed
  std::shared_ptr<Ergometer> ergometer;    ///< null when there is none (plain rehastim1)
  /// The RehaStim2 driver: stimulator + MOTOmed (rehastim2), or the MOTOmed link only
  /// (motomed, rehastim1+motomed), whose stimulator nobody starts.
  std::shared_ptr<Rehastim2Driver> rehastim2;
};

/// Opens the drivers for a hardware spec (throws std::runtime_error when a port cannot
/// be opened, std::invalid_argument for "sim", which the caller builds itself). Through a
/// MOTOmed-only link the ergometer reports faulted() also when the link itself has latched
/// a fault (nothing else would show it: its stimulator is not the session's).
HardwareDevices open_devices(const DeviceSpec& spec);

}  // namespace fesctl::devices
