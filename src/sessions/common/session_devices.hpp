#pragma once
// The devices a cycling session runs on, opened by the command line from `--devices` and
// handed to the session: a stimulator, an ergometer (crank sensor / trainer) and the clock
// the runtime loop sleeps on. A session never parses `--devices`; it takes this bundle.
//
//   sim                   simulated_cycling_devices(): the virtual cyclist of plants/ in a
//                         SimulatedWorld, advanced by the loop's clock (WorldClock)
//   rehastim2:/dev/tty.., open_hardware_devices(): devices/device_spec.hpp's drivers on
//   rehastim1:..+motomed:.. SteadyClock
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "fesctl/devices/device_spec.hpp"
#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/plants/cyclist_parameters.hpp"
#include "fesctl/runtime/clock.hpp"
#include "fesctl/runtime/wall_pacer.hpp"
#include "fesctl/sessions/common/stimulation_request.hpp"
#include "fesctl/simulation/simulated_world.hpp"

namespace fesctl::sessions {

/// The runtime's clock in simulation: sleeping until t advances the virtual world to t
/// (and, with `--realtime`, runtime/wall_pacer.hpp, waits for the wall clock to reach t).
class WorldClock final : public runtime::Clock {
 public:
  explicit WorldClock(simulation::SimulatedWorld& world)
      : world_(world), paced_(runtime::wall_pacing_requested()) {}
  double now_s() const noexcept override { return world_.time_s(); }
  void sleep_until(double t_s) noexcept override {
    world_.advance_to(t_s);
    if (paced_) pacer_.wait_until(t_s);
  }
  bool simulated() const noexcept override { return true; }

 private:
  simulation::SimulatedWorld& world_;
  bool paced_ = false;
  runtime::WallPacer pacer_;
};

struct SessionDevices {
  std::string spec;  ///< the `--devices` text, for the log and the summary
  std::shared_ptr<devices::Stimulator> stimulator;
  std::shared_ptr<devices::Ergometer> ergometer;
  std::unique_ptr<runtime::Clock> clock;
  /// Simulated devices only: the virtual world the devices act on, and its subject.
  std::unique_ptr<simulation::SimulatedWorld> world;
  std::optional<plants::VirtualSubject> subject;
  bool simulated() const { return world != nullptr; }
};

/// The virtual subject `subject` (plants::subject_preset) on a simulated stimulator and
/// trainer, its noise seeded by `seed`. Throws std::invalid_argument "subject = 'X': ..."
/// for an unknown subject.
SessionDevices simulated_cycling_devices(const std::string& subject, std::uint64_t seed);

/// Throws std::invalid_argument naming the spec when it has no stimulator or no crank
/// sensor / trainer (checked from the spec alone, before any port is opened).
void require_stimulator_and_crank(const devices::DeviceSpec& spec, const std::string& spec_text);

/// Opens the hardware of `spec` (devices::open_devices); requires a stimulator and a
/// crank sensor / trainer (std::invalid_argument naming the spec, before any port is
/// opened where the spec already shows it; std::runtime_error when a port cannot be
/// opened). Before any port is opened, `stimulation` (every limit of the session's files,
/// by key) is checked against the device's limits: std::invalid_argument naming the key.
SessionDevices open_hardware_devices(const devices::DeviceSpec& spec, const std::string& spec_text,
                                     const StimulationRequest& stimulation);

}  // namespace fesctl::sessions
