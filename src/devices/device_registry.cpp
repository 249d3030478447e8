#include "fesctl/devices/device_registry.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::devices {
namespace {

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-'; }

/// "123" / "150.5" as the shortest text that reads back the same number.
std::string canonical_number(const std::string& text, const std::string& key, const std::string& value) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    // decimal and finite only (stod also reads "nan", "inf" and hex floats)
    if (used == value.size() && std::isfinite(v) && value.find_first_of("xX") == std::string::npos) {
      return fmt::format("{}", v);
    }
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(fmt::format("--devices '{}': option {}={} is not a number", text, key, value));
}

std::string join_choices(const std::vector<std::string>& choices) {
  std::string s;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    s += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  }
  return s;
}

}  // namespace

void DeviceRegistry::add(DeviceKindInfo kind) {
  if (kind.name.empty()) throw std::logic_error("device kind without a name");
  for (char c : kind.name) {
    if (!word_char(c) || std::isupper(static_cast<unsigned char>(c)) != 0) {
      throw std::logic_error(fmt::format("device kind '{}': the name must be a word of [a-z0-9_-]", kind.name));
    }
  }
  if (find(kind.name)) throw std::logic_error(fmt::format("device kind '{}' registered twice", kind.name));
  if (!kind.brings_stimulator && !kind.brings_crank && !kind.brings_pitch_sensor && !kind.brings_dial) {
    throw std::logic_error(fmt::format(
        "device kind '{}' brings neither a stimulator, a crank, a pitch sensor nor a dial", kind.name));
  }
  for (DeviceOptionInfo& o : kind.options) {
    if (o.default_value.empty()) {
      throw std::logic_error(fmt::format("device kind '{}': option '{}' has no default", kind.name, o.key));
    }
    if (o.choices.empty()) o.default_value = canonical_number(kind.name, o.key, o.default_value);
  }
  kinds_.push_back(std::make_shared<const DeviceKindInfo>(std::move(kind)));
}

std::shared_ptr<const DeviceKindInfo> DeviceRegistry::find(std::string_view name) const {
  for (const auto& k : kinds_) {
    if (k->name == name) return k;
  }
  return nullptr;
}

std::string DeviceRegistry::synopsis() const {
  std::string s;
  for (const auto& k : kinds_) {
    if (!s.empty()) s += ", ";
    s += k->takes_port ? k->name + ":PORT" : k->name;
  }
  return s;
}

DeviceSpec DeviceRegistry::parse(const std::string& text) const {
  // Split at every '+' that starts a new device: a word followed by ':', or a kind without
  // a port followed by ',', '+' or the end. Any other '+' belongs to the port path.
  std::vector<std::string> pieces;
  std::size_t begin = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '+') continue;
    std::size_t j = i + 1;
    while (j < text.size() && word_char(text[j])) ++j;
    const std::string word = text.substr(i + 1, j - i - 1);
    const bool word_colon = !word.empty() && j < text.size() && text[j] == ':';
    const auto portless = find(word);
    const bool bare_kind = portless && !portless->takes_port &&
                           (j == text.size() || text[j] == '+' || text[j] == ',');
    if (word_colon || bare_kind) {
      pieces.push_back(text.substr(begin, i - begin));
      begin = i + 1;
    }
  }
  pieces.push_back(text.substr(begin));

  DeviceSpec spec;
  for (const std::string& piece : pieces) {
    std::size_t name_end = 0;
    while (name_end < piece.size() && word_char(piece[name_end])) ++name_end;
    const std::string name = piece.substr(0, name_end);
    const auto kind = find(name);
    if (!kind) {
      if (name_end < piece.size() && piece[name_end] == ':') {
        throw std::invalid_argument(
            fmt::format("--devices '{}': unknown device '{}' ({})", text, name, synopsis()));
      }
      throw std::invalid_argument(
          fmt::format("--devices '{}': part '{}': expected {}", text, piece, synopsis()));
    }
    DevicePart part;
    part.kind = kind;
    std::string rest = piece.substr(name_end);
    if (kind->takes_port) {
      if (rest.empty() || rest[0] != ':') {
        throw std::invalid_argument(
            fmt::format("--devices '{}': missing serial port path in '{}' ({}:PORT)", text, piece, name));
      }
      rest.erase(0, 1);
      const std::size_t comma = rest.find(',');
      part.port = rest.substr(0, comma);
      rest = comma == std::string::npos ? "" : rest.substr(comma);
      if (part.port.empty()) {
        throw std::invalid_argument(fmt::format("--devices '{}': missing serial port path in '{}'", text, piece));
      }
    } else if (!rest.empty() && rest[0] != ',') {
      throw std::invalid_argument(fmt::format("--devices '{}': '{}' takes no port ({})", text, name, piece));
    }
    // rest is "" or ",key=value,..."
    std::vector<std::pair<std::string, std::string>> given;
    std::size_t comma = rest.empty() ? std::string::npos : 0;
    while (comma != std::string::npos) {
      const std::size_t next = rest.find(',', comma + 1);
      const std::string option =
          rest.substr(comma + 1, next == std::string::npos ? std::string::npos : next - comma - 1);
      const std::size_t eq = option.find('=');
      if (eq == std::string::npos) {
        throw std::invalid_argument(
            fmt::format("--devices '{}': option '{}' of {} is not key=value", text, option, name));
      }
      given.emplace_back(option.substr(0, eq), option.substr(eq + 1));
      comma = next;
    }
    for (const auto& [key, value] : given) {
      bool known = false;
      for (const DeviceOptionInfo& o : kind->options) known = known || o.key == key;
      if (!known) {
        throw std::invalid_argument(fmt::format("--devices '{}': unknown option '{}' for {}", text, key, name));
      }
      int times = 0;
      for (const auto& other : given) times += other.first == key ? 1 : 0;
      if (times > 1) {  // which one was meant? refused rather than the last one winning
        throw std::invalid_argument(
            fmt::format("--devices '{}': option '{}' of {} is given twice", text, key, name));
      }
    }
    // canonical: the kind's order, defaults left out
    for (const DeviceOptionInfo& o : kind->options) {
      const std::string* value = nullptr;
      for (const auto& [key, v] : given) {
        if (key == o.key) value = &v;
      }
      if (value == nullptr) continue;
      std::string canonical = *value;
      if (o.choices.empty()) {
        canonical = canonical_number(text, o.key, *value);
      } else {
        bool allowed = false;
        for (const std::string& c : o.choices) allowed = allowed || c == *value;
        if (!allowed) {
          throw std::invalid_argument(
              fmt::format("--devices '{}': {}={} ({})", text, o.key, *value, join_choices(o.choices)));
        }
      }
      if (canonical != o.default_value) part.options.emplace_back(o.key, canonical);
    }
    if (kind->validate) {
      try {
        kind->validate(part);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format("--devices '{}': {}: {}", text, piece, e.what()));
      }
    }
    spec.parts.push_back(std::move(part));
  }

  // At most one stimulator, crank, pitch sensor and dial, the stimulator first, a port each.
  const std::vector<DevicePart>& parts = spec.parts;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const DeviceKindInfo& k = *parts[i].kind;
    for (std::size_t j = 0; j < i; ++j) {
      const DeviceKindInfo& earlier = *parts[j].kind;
      if (k.brings_crank && earlier.brings_crank) {
        throw std::invalid_argument(fmt::format(
            "--devices '{}': '{}' {}; drop '+{}' (one crank per rider)", text, pieces[j],
            earlier.own_crank_note, pieces[i]));
      }
      if ((k.brings_pitch_sensor && earlier.brings_pitch_sensor) || (k.brings_dial && earlier.brings_dial)) {
        throw std::invalid_argument(fmt::format("--devices '{}': '{}' and '{}' are both {}; one is enough",
                                                text, pieces[j], pieces[i],
                                                k.brings_dial ? "intensity dials" : "foot-pitch sensors"));
      }
      if (k.brings_stimulator && earlier.brings_stimulator) {
        throw std::invalid_argument(fmt::format(
            "--devices '{}': '{}' and '{}' are both stimulators; the part after '+' must be a crank device "
            "(e.g. motomed:PORT)",
            text, pieces[j], pieces[i]));
      }
      if (k.brings_stimulator && !earlier.brings_stimulator) {
        throw std::invalid_argument(fmt::format(
            "--devices '{}': '{}' is not a stimulator; write the stimulator first: '{}+{}'", text, pieces[j],
            pieces[i], pieces[j]));
      }
      if (!parts[i].port.empty() && parts[i].port == parts[j].port) {
        throw std::invalid_argument(fmt::format(
            "--devices '{}': both parts name the port '{}'; each device needs a port of its own", text,
            parts[i].port));
      }
    }
  }
  spec.kind = parts.front().kind->name;
  spec.port = parts.front().port;
  return spec;
}

DeviceRegistry& device_registry() {
  static DeviceRegistry registry = [] {
    DeviceRegistry r;
    for (DeviceKindInfo& k : builtin_device_kinds()) r.add(std::move(k));
    return r;
  }();
  return registry;
}

}  // namespace fesctl::devices
