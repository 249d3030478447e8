#pragma once
// One device kind of the `--devices` grammar, as its folder registers it with the device
// registry (device_registry.hpp): its name, the options it takes after its port, what it
// brings to a session (a stimulator, a crank, a foot-pitch sensor, an intensity dial), and
// how it opens and self-tests its devices. A spec joins at most one of each with '+'; see
// device_spec.hpp.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fesctl/devices/device_check.hpp"
#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/input_devices.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/devices/stimulator_range.hpp"

namespace fesctl::devices {

class Rehastim2Driver;
struct DeviceKindInfo;

/// One ",key=value" option a kind accepts after its port.
struct DeviceOptionInfo {
  std::string key;
  std::string help;
  std::vector<std::string> choices;  ///< the allowed words; empty: the value is a number
  std::string default_value;         ///< canonical text of the default
};

/// One '+'-separated part of a spec, parsed: its kind, its port (empty for kinds without
/// one) and the options that differ from their defaults, canonical and in the kind's order.
struct DevicePart {
  std::shared_ptr<const DeviceKindInfo> kind;
  std::string port;
  std::vector<std::pair<std::string, std::string>> options;

  /// The option's canonical value, its default when not given. Throws std::logic_error for
  /// a key the kind does not declare (a programming error, never user input).
  const std::string& option(std::string_view key) const;
  /// option(key) as a number (the registry has checked that it is one).
  double number(std::string_view key) const;
  /// The part's canonical text: "kind:port,key=value" (non-default options only).
  std::string text() const;
};

/// What opening a spec gives: each part fills the roles it brings.
struct HardwareDevices {
  std::shared_ptr<Stimulator> stimulator;  ///< null when no part brings one (motomed alone)
  std::shared_ptr<Ergometer> ergometer;    ///< null when there is none (plain rehastim1)
  /// The RehaStim2 driver when a part runs one: stimulator + MOTOmed (rehastim2), or the
  /// MOTOmed link only (motomed, rehastim1+motomed), whose stimulator nobody starts.
  std::shared_ptr<Rehastim2Driver> rehastim2;
  std::shared_ptr<PitchSensor> pitch_sensor;  ///< the drop-foot session's foot-pitch input (razor_imu)
  std::shared_ptr<IntensityDial> dial;        ///< the manual intensity dial (arduino_dial)
};

/// `device`, also keeping `needed` alive until the device is gone (an emulated device the
/// driver talks to): callers keep only the interface pointers they use, so what a device
/// needs must travel with each of them. `needed` is released after `device`.
template <class T>
std::shared_ptr<T> keeping_alive(std::shared_ptr<T> device, std::shared_ptr<void> needed) {
  struct Both {
    std::shared_ptr<void> needed;  // declared first: destroyed last
    std::shared_ptr<T> device;
  };
  auto both = std::make_shared<Both>(Both{std::move(needed), std::move(device)});
  T* raw = both->device.get();
  return std::shared_ptr<T>(std::move(both), raw);
}

struct DeviceKindInfo {
  std::string name;     ///< the word before ':' ("rehastim2") or the whole part ("sim")
  std::string summary;  ///< one line for `fesctl devices kinds` and the --devices help
  std::string example;  ///< a spec with this kind that parses (tests and docs use it)
  bool takes_port = true;
  bool brings_stimulator = false;
  bool brings_crank = false;
  bool brings_pitch_sensor = false;  ///< a foot-pitch input (input_devices.hpp)
  bool brings_dial = false;          ///< a manual intensity dial
  /// Why a second crank cannot join this kind's ("brings its own MOTOmed on the same link").
  std::string own_crank_note = "brings its own crank";
  std::vector<DeviceOptionInfo> options;
  /// Checks the options together (the registry has checked each value's form); throws
  /// std::invalid_argument naming the offending value. May be empty.
  std::function<void(const DevicePart&)> validate;
  /// The part's settings in words, for `fesctl devices spec`.
  std::function<std::string(const DevicePart&)> describe;
  /// Opens the part's devices into `out` (throws std::runtime_error naming the port that
  /// cannot be opened). Empty: the caller builds the devices itself (sim, from simulation/).
  std::function<void(const DevicePart&, HardwareDevices& out)> open;
  /// The safe self-test behind `fesctl devices check` (never delivers current). Empty: the
  /// kind has no hardware to test.
  std::function<DeviceCheckReport(const DevicePart&, const DeviceCheckSettings&)> self_test;
  /// What can be checked of a channel list before any port is opened (the RehaStim's
  /// (5.30)-(5.31)); throws std::invalid_argument. May be empty.
  std::function<void(const ChannelListConfig&)> check_channel_list;
  /// The stimulator's range (kinds that bring one and have a fixed range; the simulated
  /// stimulator has none).
  std::optional<StimulatorRange> stimulator_range;
};

}  // namespace fesctl::devices
