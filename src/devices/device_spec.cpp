#include "devices/device_spec.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::devices {
namespace {

double to_number(const std::string& key, const std::string& value) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used == value.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(fmt::format("--devices: option {}={} is not a number", key, value));
}

}  // namespace

DeviceSpec parse_device_spec(const std::string& text) {
  DeviceSpec spec;
  if (text == "sim") return spec;
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument(fmt::format(
        "--devices '{}': expected sim, rehastim2:PORT or rehastim1:PORT", text));
  }
  const std::string kind = text.substr(0, colon);
  std::string rest = text.substr(colon + 1);
  if (kind == "rehastim2") {
    spec.kind = DeviceKind::rehastim2;
  } else if (kind == "rehastim1") {
    spec.kind = DeviceKind::rehastim1;
  } else {
    throw std::invalid_argument(fmt::format(
        "--devices '{}': unknown device '{}' (sim, rehastim2, rehastim1)", text, kind));
  }
  std::size_t comma = rest.find(',');
  spec.port = rest.substr(0, comma);
  if (spec.port.empty()) {
    throw std::invalid_argument(fmt::format("--devices '{}': missing serial port path", text));
  }
  while (comma != std::string::npos) {
    const std::size_t next = rest.find(',', comma + 1);
    const std::string option = rest.substr(comma + 1, next == std::string::npos ? std::string::npos : next - comma - 1);
    const std::size_t eq = option.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument(fmt::format("--devices '{}': option '{}' is not key=value", text, option));
    }
    const std::string key = option.substr(0, eq);
    const std::string value = option.substr(eq + 1);
    if (key == "watchdog_ms" && spec.kind == DeviceKind::rehastim2) {
      spec.rehastim2.watchdog_period_ms = to_number(key, value);
    } else if (key == "ack_timeout_ms") {
      spec.rehastim2.ack_timeout_ms = spec.rehastim1.ack_timeout_ms = to_number(key, value);
    } else if (key == "trainer" && spec.kind == DeviceKind::rehastim2) {
      if (value != "legs" && value != "arms") {
        throw std::invalid_argument(fmt::format("--devices: trainer={} (legs or arms)", value));
      }
      spec.rehastim2.motomed_trainer = value == "arms" ? 1 : 0;
    } else {
      throw std::invalid_argument(
          fmt::format("--devices '{}': unknown option '{}' for {}", text, key, kind));
    }
    comma = next;
  }
  spec.rehastim2.validate();
  spec.rehastim1.validate();
  return spec;
}

std::string to_string(const DeviceSpec& spec) {
  switch (spec.kind) {
    case DeviceKind::sim: return "sim";
    case DeviceKind::rehastim2: return "rehastim2:" + spec.port;
    case DeviceKind::rehastim1: return "rehastim1:" + spec.port;
  }
  return "?";
}

HardwareDevices open_devices(const DeviceSpec& spec) {
  HardwareDevices out;
  switch (spec.kind) {
    case DeviceKind::sim:
      throw std::invalid_argument("open_devices: 'sim' devices are built from simulation/");
    case DeviceKind::rehastim2: {
      out.rehastim2 = std::make_shared<Rehastim2Driver>(spec.port, spec.rehastim2);
      out.stimulator = std::make_shared<Rehastim2Stimulator>(out.rehastim2);
      out.ergometer = std::make_shared<MotomedErgometer>(out.rehastim2);
      return out;
    }
    case DeviceKind::rehastim1:
      out.stimulator = std::make_shared<Rehastim1Stimulator>(spec.port, spec.rehastim1);
      return out;
  }
  return out;
}

}  // namespace fesctl::devices
