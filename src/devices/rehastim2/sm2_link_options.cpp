#include "fesctl/devices/rehastim2/sm2_link_options.hpp"

#include <fmt/format.h>

namespace fesctl::devices {

std::vector<DeviceOptionInfo> sm2_link_options() {
  const Rehastim2Options d{};
  return {
      {"watchdog_ms", "longest silence on the link before a watchdog packet, ms", {}, fmt::format("{}", d.watchdog_period_ms)},
      {"ack_timeout_ms", "wait for an acknowledgement before a resend, ms", {}, fmt::format("{}", d.ack_timeout_ms)},
      {"trainer", "the MOTOmed's trainer", {"legs", "arms"}, d.motomed_trainer == 1 ? "arms" : "legs"},
  };
}

Rehastim2Options sm2_link_settings(const DevicePart& part) {
  Rehastim2Options o;
  o.watchdog_period_ms = part.number("watchdog_ms");
  o.ack_timeout_ms = part.number("ack_timeout_ms");
  o.motomed_trainer = part.option("trainer") == "arms" ? 1 : 0;
  return o;
}

std::string describe_sm2_link(const Rehastim2Options& link) {
  return fmt::format("watchdog {} ms, ack timeout {} ms, trainer {}", link.watchdog_period_ms,
                     link.ack_timeout_ms, link.motomed_trainer == 1 ? "arms" : "legs");
}

}  // namespace fesctl::devices
