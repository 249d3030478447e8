#include "fesctl/sessions/common/session_devices.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/plants/virtual_cyclist.hpp"
#include "fesctl/simulation/simulated_devices.hpp"

namespace fesctl::sessions {

SessionDevices simulated_cycling_devices(const std::string& subject, std::uint64_t seed) {
  SessionDevices d;
  d.spec = "sim";
  try {
    d.subject = plants::subject_preset(subject);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("subject = '{}': {}", subject, e.what()));
  }
  d.world = std::make_unique<simulation::SimulatedWorld>(plants::VirtualCyclist(d.subject->cyclist, seed));
  d.stimulator = std::make_shared<simulation::SimulatedStimulator>(*d.world);
  d.ergometer = std::make_shared<simulation::SimulatedErgometer>(*d.world);
  d.clock = std::make_unique<WorldClock>(*d.world);
  return d;
}

void require_stimulator_and_crank(const devices::DeviceSpec& spec, const std::string& spec_text) {
  if (!spec.has_stimulator()) {
    throw std::invalid_argument(fmt::format(
        "--devices {}: a cycling session needs a stimulator; a MOTOmed link alone has none "
        "(join it to a RehaStim: rehastim1:PORT+{})",
        spec_text, spec_text));
  }
  if (!spec.has_crank()) {
    throw std::invalid_argument(fmt::format(
        "--devices {}: a cycling session needs a crank sensor / trainer, and the RehaStim "
        "(ScienceMode1) has none; add the MOTOmed of a RehaStim2 on its own port: {}+motomed:PORT",
        spec_text, spec_text));
  }
}

SessionDevices open_hardware_devices(const devices::DeviceSpec& spec, const std::string& spec_text,
                                     const StimulationRequest& stimulation) {
  require_stimulator_and_crank(spec, spec_text);
  stimulation.check_against(spec);  // the device's limits, before any port is opened
  devices::HardwareDevices hw = devices::open_devices(spec);
  if (!hw.ergometer) {
    throw std::invalid_argument(
        fmt::format("--devices {}: a cycling session needs a crank sensor / trainer, this device has none", spec_text));
  }
  SessionDevices d;
  d.spec = spec_text;
  d.stimulator = hw.stimulator;
  d.ergometer = hw.ergometer;
  d.clock = std::make_unique<runtime::SteadyClock>();
  return d;
}

}  // namespace fesctl::sessions
