#include "fesctl/devices/device_spec.hpp"

#include <cctype>
#include <stdexcept>
#include <vector>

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

const char* kind_name(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::sim: return "sim";
    case DeviceKind::rehastim2: return "rehastim2";
    case DeviceKind::rehastim1: return "rehastim1";
    case DeviceKind::motomed: return "motomed";
  }
  return "?";
}

/// One '+'-separated part: a device kind, its port and its options.
struct Part {
  DeviceKind kind = DeviceKind::sim;
  std::string port;
  Rehastim2Options rehastim2{};
  Rehastim1Options rehastim1{};
};

/// Splits at every '+' that starts a new device: a word followed by ':', or "sim" at the
/// end / before the next '+'. Any other '+' belongs to the port path.
std::vector<std::string> split_parts(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '+') continue;
    std::size_t j = i + 1;
    while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) != 0 || text[j] == '_')) ++j;
    const bool word_colon = j > i + 1 && j < text.size() && text[j] == ':';
    const bool sim = text.compare(i + 1, j - i - 1, "sim") == 0 && (j == text.size() || text[j] == '+');
    if (word_colon || sim) {
      parts.push_back(text.substr(begin, i - begin));
      begin = i + 1;
    }
  }
  parts.push_back(text.substr(begin));
  return parts;
}

Part parse_part(const std::string& text, const std::string& part) {
  Part p;
  if (part == "sim") return p;
  const std::size_t colon = part.find(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument(fmt::format(
        "--devices '{}': part '{}': expected sim, rehastim2:PORT, rehastim1:PORT or "
        "rehastim1:PORT+motomed:PORT",
        text, part));
  }
  const std::string kind = part.substr(0, colon);
  const std::string rest = part.substr(colon + 1);
  if (kind == "rehastim2") {
    p.kind = DeviceKind::rehastim2;
  } else if (kind == "rehastim1") {
    p.kind = DeviceKind::rehastim1;
  } else if (kind == "motomed") {
    p.kind = DeviceKind::motomed;
  } else {
    throw std::invalid_argument(fmt::format(
        "--devices '{}': unknown device '{}' (sim, rehastim2, rehastim1, motomed)", text, kind));
  }
  const bool sm2_link = p.kind == DeviceKind::rehastim2 || p.kind == DeviceKind::motomed;
  std::size_t comma = rest.find(',');
  p.port = rest.substr(0, comma);
  if (p.port.empty()) {
    throw std::invalid_argument(
        fmt::format("--devices '{}': missing serial port path in '{}'", text, part));
  }
  while (comma != std::string::npos) {
    const std::size_t next = rest.find(',', comma + 1);
    const std::string option =
        rest.substr(comma + 1, next == std::string::npos ? std::string::npos : next - comma - 1);
    const std::size_t eq = option.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument(
          fmt::format("--devices '{}': option '{}' of {} is not key=value", text, option, kind));
    }
    const std::string key = option.substr(0, eq);
    const std::string value = option.substr(eq + 1);
    if (key == "watchdog_ms" && sm2_link) {
      p.rehastim2.watchdog_period_ms = to_number(key, value);
    } else if (key == "ack_timeout_ms" && sm2_link) {
      p.rehastim2.ack_timeout_ms = to_number(key, value);
    } else if (key == "ack_timeout_ms") {
      p.rehastim1.ack_timeout_ms = to_number(key, value);
    } else if (key == "trainer" && sm2_link) {
      if (value != "legs" && value != "arms") {
        throw std::invalid_argument(fmt::format("--devices: trainer={} (legs or arms)", value));
      }
      p.rehastim2.motomed_trainer = value == "arms" ? 1 : 0;
    } else {
      throw std::invalid_argument(
          fmt::format("--devices '{}': unknown option '{}' for {}", text, key, kind));
    }
    comma = next;
  }
  try {
    p.rehastim2.validate();
    p.rehastim1.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("--devices '{}': {}: {}", text, part, e.what()));
  }
  return p;
}

std::string part_text(DeviceKind kind, const std::string& port, const Rehastim2Options& sm2,
                      const Rehastim1Options& sm1) {
  std::string s = fmt::format("{}:{}", kind_name(kind), port);
  if (kind == DeviceKind::rehastim1) {
    if (sm1.ack_timeout_ms != Rehastim1Options{}.ack_timeout_ms) {
      s += fmt::format(",ack_timeout_ms={}", sm1.ack_timeout_ms);
    }
    return s;
  }
  const Rehastim2Options defaults{};
  if (sm2.watchdog_period_ms != defaults.watchdog_period_ms) {
    s += fmt::format(",watchdog_ms={}", sm2.watchdog_period_ms);
  }
  if (sm2.ack_timeout_ms != defaults.ack_timeout_ms) s += fmt::format(",ack_timeout_ms={}", sm2.ack_timeout_ms);
  if (sm2.motomed_trainer != defaults.motomed_trainer) s += ",trainer=arms";
  return s;
}

/// The MOTOmed through a RehaStim2 link whose stimulator is never started: besides the
/// MOTOmed's own faults, a fault the link latched (port vanished, unanswered command,
/// UnknownCommand) must stop the session, since nobody looks at that stimulator's status.
class MotomedLinkErgometer final : public Ergometer {
 public:
  explicit MotomedLinkErgometer(std::shared_ptr<Rehastim2Driver> driver)
      : driver_(driver), motomed_(std::move(driver)) {}
  CrankSample read() noexcept override { return motomed_.read(); }
  double sample_age_s() const noexcept override { return motomed_.sample_age_s(); }
  void set_resistance(double level) noexcept override { motomed_.set_resistance(level); }
  void set_mode(ErgometerMode mode) noexcept override { motomed_.set_mode(mode); }
  void set_motor_cadence_rpm(double rpm) noexcept override { motomed_.set_motor_cadence_rpm(rpm); }
  bool faulted() const noexcept override {
    return motomed_.faulted() || driver_->status().fault != StimulatorFault::none;
  }

 private:
  std::shared_ptr<Rehastim2Driver> driver_;
  MotomedErgometer motomed_;
};

}  // namespace

DeviceSpec parse_device_spec(const std::string& text) {
  DeviceSpec spec;
  if (text == "sim") return spec;
  const std::vector<std::string> parts = split_parts(text);
  if (parts.size() > 2) {
    throw std::invalid_argument(fmt::format(
        "--devices '{}': {} parts joined by '+'; at most two: a stimulator and a crank device "
        "(rehastim1:PORT+motomed:PORT)",
        text, parts.size()));
  }
  const Part first = parse_part(text, parts[0]);
  spec.kind = first.kind;
  spec.port = first.port;
  spec.rehastim2 = first.rehastim2;
  spec.rehastim1 = first.rehastim1;
  if (parts.size() == 1) return spec;

  const Part second = parse_part(text, parts[1]);
  if (second.kind != DeviceKind::motomed) {
    throw std::invalid_argument(fmt::format(
        "--devices '{}': the part after '+' must be the crank device motomed:PORT, not '{}'", text,
        parts[1]));
  }
  switch (first.kind) {
    case DeviceKind::rehastim1: break;
    case DeviceKind::rehastim2:
      throw std::invalid_argument(fmt::format(
          "--devices '{}': '{}' brings its own MOTOmed on the same link; drop '+{}' (a second "
          "MOTOmed is joined only to a rehastim1 stimulator)",
          text, parts[0], parts[1]));
    case DeviceKind::sim:
      throw std::invalid_argument(fmt::format(
          "--devices '{}': 'sim' simulates its own crank; '+{}' needs a hardware stimulator "
          "(rehastim1:PORT)",
          text, parts[1]));
    case DeviceKind::motomed:
      throw std::invalid_argument(fmt::format(
          "--devices '{}': '{}' is not a stimulator; write the stimulator first: "
          "rehastim1:PORT+motomed:PORT",
          text, parts[0]));
  }
  if (second.port == first.port) {
    throw std::invalid_argument(fmt::format(
        "--devices '{}': both parts name the port '{}'; the RehaStim and the RehaStim2 need a "
        "port each",
        text, first.port));
  }
  spec.motomed = MotomedLinkSpec{second.port, second.rehastim2};
  return spec;
}

std::string to_string(const DeviceSpec& spec) {
  if (spec.kind == DeviceKind::sim) return "sim";
  std::string s = part_text(spec.kind, spec.port, spec.rehastim2, spec.rehastim1);
  if (spec.motomed) {
    s += '+';
    s += part_text(DeviceKind::motomed, spec.motomed->port, spec.motomed->rehastim2, {});
  }
  return s;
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
      if (spec.motomed) {
        out.rehastim2 = std::make_shared<Rehastim2Driver>(spec.motomed->port, spec.motomed->rehastim2);
        out.ergometer = std::make_shared<MotomedLinkErgometer>(out.rehastim2);
      }
      return out;
    case DeviceKind::motomed:
      out.rehastim2 = std::make_shared<Rehastim2Driver>(spec.port, spec.rehastim2);
      out.ergometer = std::make_shared<MotomedLinkErgometer>(out.rehastim2);
      return out;
  }
  return out;
}

}  // namespace fesctl::devices
