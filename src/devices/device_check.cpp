#include "fesctl/devices/device_check.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/device_spec.hpp"

namespace fesctl::devices {
namespace {

void validate_durations_and_channel(double idle_s, double soak_s, int channel) {
  if (!(idle_s >= 0.0 && idle_s <= 24 * 3600.0)) {
    throw std::invalid_argument(fmt::format("--idle-s = {} outside 0..86400", idle_s));
  }
  if (!(soak_s >= 0.0 && soak_s <= 24 * 3600.0)) {
    throw std::invalid_argument(fmt::format("--soak-s = {} outside 0..86400", soak_s));
  }
  if (channel < 1 || channel > 8) {
    throw std::invalid_argument(fmt::format("--channel = {} outside 1..8", channel));
  }
}

}  // namespace

void DeviceCheckSettings::validate() const { validate_durations_and_channel(idle_s, soak_s, channel); }

void DeviceCheckOptions::validate() const {
  if (port.empty()) throw std::invalid_argument("--port: empty serial port path");
  if (protocol != 1 && protocol != 2) {
    throw std::invalid_argument(fmt::format("--protocol: sm{} (sm1 or sm2)", protocol));
  }
  validate_durations_and_channel(idle_s, soak_s, channel);
}

std::string DeviceCheckOptions::spec_text() const {
  validate();
  return fmt::format("{}:{}", protocol == 2 ? "rehastim2" : "rehastim1", port);
}

void finish_report(DeviceCheckReport& r) {
  r.passed = !r.steps.empty() && r.fault.empty();
  for (const DeviceCheckStep& s : r.steps) r.passed = r.passed && s.ok;
}

DeviceCheckReport run_device_check(const DeviceCheckOptions& options) {
  const std::vector<DeviceCheckReport> reports =
      run_device_check(parse_device_spec(options.spec_text()), options.settings());
  return reports.at(0);
}

std::vector<DeviceCheckReport> run_device_check(const DeviceSpec& spec, const DeviceCheckSettings& settings) {
  settings.validate();
  std::vector<DeviceCheckReport> reports;
  for (const DevicePart& part : spec.parts) {
    DeviceCheckReport r;
    if (part.kind->self_test) {
      r = part.kind->self_test(part, settings);
    } else {
      // nothing behind it to talk to (the simulated devices): say so, and pass
      r.port = part.port;
      r.protocol = "none";
      r.steps.push_back({fmt::format("{}: no hardware to test", part.kind->name), true, part.kind->summary, 0.0});
      finish_report(r);
    }
    r.part = part.text();
    reports.push_back(std::move(r));
  }
  return reports;
}

}  // namespace fesctl::devices
