#include "fesctl/devices/razor_imu/razor_ypr_codec.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <system_error>

namespace fesctl::devices {

std::optional<RazorYpr> decode_razor_ypr(std::string_view line) noexcept {
  constexpr std::string_view kPrefix = "#YPR=";
  if (line.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  std::array<double, 3> v{};
  const char* p = line.data() + kPrefix.size();
  const char* const end = line.data() + line.size();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto [next, ec] = std::from_chars(p, end, v[i]);
    if (ec != std::errc() || !std::isfinite(v[i])) return std::nullopt;
    p = next;
    if (i + 1 < v.size()) {
      if (p == end || *p != ',') return std::nullopt;
      ++p;
    }
  }
  if (p != end) return std::nullopt;
  return RazorYpr{v[0], v[1], v[2]};
}

}  // namespace fesctl::devices
