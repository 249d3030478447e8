#include "fesctl/devices/device_spec.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/device_registry.hpp"

namespace fesctl::devices {

const std::string& DevicePart::option(std::string_view key) const {
  for (const auto& [k, v] : options) {
    if (k == key) return v;
  }
  for (const DeviceOptionInfo& o : kind->options) {
    if (o.key == key) return o.default_value;
  }
  throw std::logic_error(fmt::format("device kind {} has no option '{}'", kind->name, key));
}

double DevicePart::number(std::string_view key) const { return std::stod(option(key)); }

std::string DevicePart::text() const {
  std::string s = kind->name;
  if (kind->takes_port) s += ":" + port;
  for (const auto& [k, v] : options) s += fmt::format(",{}={}", k, v);
  return s;
}

bool DeviceSpec::has_stimulator() const noexcept {
  for (const DevicePart& p : parts) {
    if (p.kind->brings_stimulator) return true;
  }
  return false;
}

bool DeviceSpec::has_crank() const noexcept {
  for (const DevicePart& p : parts) {
    if (p.kind->brings_crank) return true;
  }
  return false;
}

bool DeviceSpec::has_pitch_sensor() const noexcept {
  for (const DevicePart& p : parts) {
    if (p.kind->brings_pitch_sensor) return true;
  }
  return false;
}

bool DeviceSpec::has_dial() const noexcept {
  for (const DevicePart& p : parts) {
    if (p.kind->brings_dial) return true;
  }
  return false;
}

bool DeviceSpec::built_by_caller() const noexcept { return !parts.empty() && !parts.front().kind->open; }

void DeviceSpec::check_channel_list(const ChannelListConfig& config) const {
  for (const DevicePart& p : parts) {
    if (p.kind->brings_stimulator && p.kind->check_channel_list) p.kind->check_channel_list(config);
  }
}

void DeviceSpec::check_stimulation_limits(const std::vector<StimulationLimit>& limits) const {
  using Q = StimulationLimit::Quantity;
  for (const DevicePart& p : parts) {
    if (!p.kind->brings_stimulator || !p.kind->stimulator_range) continue;
    const StimulatorRange& r = *p.kind->stimulator_range;
    for (const StimulationLimit& l : limits) {
      double most = 0.0;
      const char* unit = "";
      switch (l.quantity) {
        case Q::current_mA:
          most = r.max_current_mA;
          unit = " mA";
          break;
        case Q::pulse_width_us:
          most = r.max_pulse_width_us;
          unit = " us";
          break;
        case Q::frequency_Hz:
          most = r.max_frequency_Hz;
          unit = " Hz";
          break;
        case Q::channel_count:
          most = r.channels;
          unit = " channels";
          break;
      }
      if (!(l.value >= 0.0 && l.value <= most)) {
        throw std::invalid_argument(fmt::format("{} = {}{} is outside the {}'s range 0-{}{} (--devices {})",
                                                l.key, l.value, unit, r.device, most, unit, p.text()));
      }
    }
  }
}

DeviceSpec parse_device_spec(const std::string& text) { return device_registry().parse(text); }

std::string to_string(const DeviceSpec& spec) {
  std::string s;
  for (const DevicePart& p : spec.parts) {
    if (!s.empty()) s += '+';
    s += p.text();
  }
  return s;
}

HardwareDevices open_devices(const DeviceSpec& spec) {
  HardwareDevices out;
  for (const DevicePart& p : spec.parts) {
    if (!p.kind->open) {
      throw std::invalid_argument(
          fmt::format("open_devices: '{}' devices are built by the caller (simulation/)", p.kind->name));
    }
    p.kind->open(p, out);
  }
  return out;
}

}  // namespace fesctl::devices
