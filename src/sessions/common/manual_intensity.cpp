#include "fesctl/sessions/common/manual_intensity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/device_kind.hpp"

namespace fesctl::sessions {

DialIntensity::DialIntensity(const devices::IntensityDial& dial, double full_scale_us, double start_s)
    : dial_(dial), full_scale_us_(full_scale_us), start_s_(start_s) {
  if (!(full_scale_us > 0.0) || !std::isfinite(full_scale_us)) {
    throw std::invalid_argument(
        fmt::format("dial full scale = {} us: must be a positive pulse width", full_scale_us));
  }
}

double DialIntensity::pulse_width_us(double t_s) const noexcept {
  if (t_s < start_s_) return 0.0;
  const double v = dial_.intensity();
  if (!std::isfinite(v)) return 0.0;
  return std::clamp(v, 0.0, 1.0) * full_scale_us_;
}

std::shared_ptr<devices::IntensityDial> open_session_dial(const std::string& spec_text,
                                                          const std::string& session) {
  const devices::DeviceSpec spec = devices::parse_device_spec(spec_text);
  bool others_are_sim = true;
  const devices::DevicePart* dial = nullptr;
  for (const devices::DevicePart& p : spec.parts) {
    if (p.kind->brings_dial && !p.kind->brings_stimulator && !p.kind->brings_crank)
      dial = &p;
    else if (p.kind->name != "sim")
      others_are_sim = false;
  }
  if (!others_are_sim || spec.parts.front().kind->name != "sim") {
    throw std::invalid_argument(fmt::format(
        "--devices = '{}': the {} session runs on the virtual motorised ergometer only (--devices sim, or "
        "sim+arduino_dial:PORT for the manual intensity from a dial)",
        spec_text, session));
  }
  if (dial == nullptr) return nullptr;
  devices::HardwareDevices out;
  dial->kind->open(*dial, out);
  return out.dial;
}

}  // namespace fesctl::sessions
