#include "fesctl/devices/stimulator.hpp"

namespace fesctl::devices {

std::string_view to_string(StimulatorFault fault) noexcept {
  switch (fault) {
    case StimulatorFault::none: return "none";
    case StimulatorFault::link_lost: return "link lost";
    case StimulatorFault::device_error: return "device error";
    case StimulatorFault::limit_violation: return "limit violation";
    case StimulatorFault::protocol_error: return "protocol error";
  }
  return "unknown";
}

}  // namespace fesctl::devices
