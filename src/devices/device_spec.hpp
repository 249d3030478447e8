#pragma once
// `--devices` specifications, parsed by the device registry (device_registry.hpp) from
// the kinds registered in device_kinds.cpp (and any a higher module adds, e.g. the
// emulated devices). The grammar, the same for sessions and `fesctl devices check`:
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
// Optional ",key=value" options after each path (each kind lists its own: `fesctl devices
// kinds`): watchdog_ms (SM2 link), ack_timeout_ms, trainer=legs|arms (MOTOmed), e.g.
// "rehastim2:/dev/ttyUSB0,watchdog_ms=150" or
// "rehastim1:/dev/ttyUSB0,ack_timeout_ms=150+motomed:/dev/ttyUSB1,trainer=arms".
// '+' joins at most one stimulator and one crank, the stimulator first:
// "rehastim2:P+motomed:Q" is refused, the RehaStim2 brings its own MOTOmed (one SM2 link
// serves both), a second one would be a second crank for the same rider.
// A '+' splits the text only where a device name and ':' (or a kind without a port)
// follow it, so a '+' inside a port path stays part of the path.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/ergometer.hpp"
// The drivers' types stay visible to the callers of open_devices (HardwareDevices::rehastim2,
// kMotomedMaxSpeed_rpm).
#include "fesctl/devices/rehastim1/rehastim1_driver.hpp"
#include "fesctl/devices/rehastim2/rehastim2_driver.hpp"
#include "fesctl/devices/stimulator.hpp"

namespace fesctl::devices {

/// The names of the kinds registered by devices/ itself (DeviceSpec::kind is a kind's name).
namespace DeviceKind {
inline constexpr std::string_view sim = "sim";
inline constexpr std::string_view rehastim2 = "rehastim2";
inline constexpr std::string_view rehastim1 = "rehastim1";
inline constexpr std::string_view motomed = "motomed";
}  // namespace DeviceKind

/// One limit a file sets that a stimulator must be able to deliver, named by its key
/// ("safety.max_current_mA", "stimulation.channel[2].current_mA").
struct StimulationLimit {
  enum class Quantity { current_mA, pulse_width_us, frequency_Hz, channel_count };
  std::string key;
  double value = 0.0;
  Quantity quantity = Quantity::current_mA;
};

struct DeviceSpec {
  std::string kind;  ///< the first part's kind name (compare with DeviceKind::sim, ...)
  std::string port;  ///< the first part's port (empty for kinds without one)
  std::vector<DevicePart> parts;  ///< one or two: the stimulator first

  /// A part brings a stimulator (sim, rehastim2, rehastim1, the emulated kinds).
  bool has_stimulator() const noexcept;
  /// A part brings a crank sensor / trainer (sim, rehastim2, motomed, rehastim1+motomed).
  bool has_crank() const noexcept;
  /// A part brings a foot-pitch sensor (razor_imu).
  bool has_pitch_sensor() const noexcept;
  /// A part brings a manual intensity dial (arduino_dial).
  bool has_dial() const noexcept;
  /// The first part is opened by the caller (sim: the simulated devices of simulation/).
  bool built_by_caller() const noexcept;
  /// The checks each part's kind can make of a channel list before a port is opened
  /// (RehaStim: (5.30)-(5.31)); throws std::invalid_argument.
  void check_channel_list(const ChannelListConfig& config) const;
  /// Checks every limit against the range of each part's stimulator
  /// (DeviceKindInfo::stimulator_range), before any port is opened; throws
  /// std::invalid_argument naming the key, its value and the device's range.
  void check_stimulation_limits(const std::vector<StimulationLimit>& limits) const;
};

/// Parses a specification with the process-wide registry; throws std::invalid_argument
/// naming the offending part.
DeviceSpec parse_device_spec(const std::string& text);
/// The canonical text: parse_device_spec(to_string(s)) gives s back (options that differ
/// from their defaults are written out, in the order the kind lists them).
std::string to_string(const DeviceSpec& spec);

/// Opens the devices of every part (throws std::runtime_error when a port cannot be
/// opened, naming it; std::invalid_argument for "sim", which the caller builds itself).
/// Through a MOTOmed-only link the ergometer reports faulted() also when the link itself
/// has latched a fault (nothing else would show it: its stimulator is not the session's).
HardwareDevices open_devices(const DeviceSpec& spec);

}  // namespace fesctl::devices
