#pragma once
// The registry of device kinds behind `--devices`: each kind is one folder under
// src/devices (or a higher module, e.g. the emulated devices) plus one registration.
// devices/ registers its own kinds from the explicit list in device_kinds.cpp -- an
// explicit list, not static registrar objects, since the linker drops an unreferenced
// object file of a static library and its registrar with it. A higher module adds its
// kinds by calling add() (emulator::add_emulated_device_kinds) before specs are parsed.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/device_spec.hpp"

namespace fesctl::devices {

class DeviceRegistry {
 public:
  /// An empty registry (tests); device_registry() is the one the program uses.
  DeviceRegistry() = default;

  /// Registers a kind; throws std::logic_error for a second kind of the same name, a name
  /// that is not a word of [a-z0-9_-], a kind that brings neither a stimulator nor a
  /// crank, or options without a default. Adding the same kind again is refused too.
  void add(DeviceKindInfo kind);
  /// The kind of this name, or null.
  std::shared_ptr<const DeviceKindInfo> find(std::string_view name) const;
  /// Every kind, in the order of registration.
  const std::vector<std::shared_ptr<const DeviceKindInfo>>& kinds() const noexcept { return kinds_; }
  /// "sim, rehastim2:PORT, ..." for help texts and errors.
  std::string synopsis() const;

  /// Parses a spec; throws std::invalid_argument naming the offending part.
  DeviceSpec parse(const std::string& text) const;

 private:
  std::vector<std::shared_ptr<const DeviceKindInfo>> kinds_;
};

/// The process-wide registry: devices/' own kinds (device_kinds.cpp) and those added by
/// higher modules. Register before threads start; parsing is read-only.
DeviceRegistry& device_registry();

/// devices/' own kinds, in the order `fesctl devices kinds` lists them (device_kinds.cpp).
std::vector<DeviceKindInfo> builtin_device_kinds();

}  // namespace fesctl::devices
