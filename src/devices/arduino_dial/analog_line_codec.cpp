#include "fesctl/devices/arduino_dial/analog_line_codec.hpp"

#include <charconv>
#include <system_error>

namespace fesctl::devices {

std::optional<int> decode_analog_line(std::string_view line, int full_scale) noexcept {
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
  if (line.empty()) return std::nullopt;
  int value = 0;
  const auto [end, ec] = std::from_chars(line.data(), line.data() + line.size(), value);
  if (ec != std::errc() || end != line.data() + line.size()) return std::nullopt;
  if (value < 0 || value > full_scale) return std::nullopt;
  return value;
}

}  // namespace fesctl::devices
