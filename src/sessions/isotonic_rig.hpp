#pragma once
// The devices and the runtime loop of the isotonic cadence session, built once and used
// by every test (Test PRBS, CT, DR): the loop code is the same whether the devices are the
// simulated ones (--devices sim: a virtual cyclist from plants/, the world advanced by the
// loop's clock) or hardware.
//
// Resistances in the session file are multiples of the trainer's nominal resistance (the
// load of the identification test); the rig turns them into device units.
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fesctl/runtime/cadence_loop.hpp"
#include "fesctl/runtime/clock.hpp"
#include "fesctl/runtime/stim_pattern_adapter.hpp"
#include "fesctl/sessions/isotonic_config.hpp"
#include "fesctl/sessions/isotonic_test_record.hpp"
#include "fesctl/simulation/simulated_devices.hpp"
#include "fesctl/simulation/simulated_world.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::sessions {

/// The runtime's clock in simulation: sleeping until t advances the virtual world to t.
class WorldClock final : public runtime::Clock {
 public:
  explicit WorldClock(simulation::SimulatedWorld& world) : world_(world) {}
  double now_s() const noexcept override { return world_.time_s(); }
  void sleep_until(double t_s) noexcept override { world_.advance_to(t_s); }
  bool simulated() const noexcept override { return true; }

 private:
  simulation::SimulatedWorld& world_;
};

class IsotonicRig {
 public:
  /// Builds the devices named by device_spec (devices/device_spec.hpp: "sim", or e.g.
  /// "rehastim2:/dev/ttyUSB0" with its MOTOmed as the trainer, or
  /// "rehastim1:/dev/ttyUSB0+motomed:/dev/ttyUSB1": a RehaStim stimulates, the MOTOmed of
  /// a RehaStim2 on the second port is the trainer) for config.subject; all checks (device
  /// spec, a stimulator and a crank present, unknown subject preset, pattern settings,
  /// RehaStim channel-list timing (5.30)-(5.31), channel limits) happen here, before any
  /// port is opened and before any stimulation. Throws std::invalid_argument naming the offending value
  /// (std::runtime_error when a port cannot be opened).
  IsotonicRig(const IsotonicConfig& config, const std::string& device_spec, const std::string& log_dir,
              const std::atomic<bool>* stop_flag = nullptr);

  /// Runs one test: resistance_factor multiplies the nominal resistance. The signals are
  /// journalled to <log_dir>/<name>.csv (flushed every second) and <name>.mat.
  TestRecord run_test(const std::string& name, runtime::IntensityCommand& command,
                      const runtime::StepSchedule& reference_rpm,
                      const runtime::StepSchedule& resistance_factor, double duration_s);

  double nominal_resistance() const { return nominal_resistance_; }
  const stim::PatternSettings& pattern_settings() const { return pattern_->settings(); }
  bool simulated() const { return world_ != nullptr; }
  /// Latency the devices' link adds (Stimulator::delivery_latency_s + the crank sample's
  /// age), included in every channel's pattern latency; 0 in simulation.
  double link_latency_s() const { return link_latency_s_; }
  /// The virtual cyclist (simulation only), e.g. for the fatigue state in the report.
  const simulation::SimulatedWorld* world() const { return world_.get(); }

  /// Hardware: the ergometer's motor drives the legs at the initial cadence (passive
  /// mode) until the measured cadence has stayed within 3 rpm of it for 0.5 s, then frees
  /// the crank (isotonic) -- on a MOTOmed what the simulation's start() does at once.
  /// Never throws: after spin_up_timeout_s (or an operator stop, or an ergometer fault)
  /// it frees the crank anyway, returns false, and the test's supervisor decides.
  bool spin_up(double resistance, double& elapsed_s);

 private:
  IsotonicConfig config_;
  std::string log_dir_;
  const std::atomic<bool>* stop_flag_ = nullptr;
  std::unique_ptr<simulation::SimulatedWorld> world_;
  std::shared_ptr<devices::Stimulator> stimulator_;
  std::shared_ptr<devices::Ergometer> ergometer_;
  std::unique_ptr<runtime::Clock> clock_;
  std::unique_ptr<stim::StimulationPattern> pattern_;
  std::unique_ptr<runtime::StimPatternAdapter> adapter_;
  std::unique_ptr<runtime::CadenceLoop> loop_;
  devices::ChannelListConfig channel_config_;
  std::vector<double> currents_mA_;
  double nominal_resistance_ = 1.0;
  double link_latency_s_ = 0.0;
  int channel_count_ = 0;
};

/// The stimulation pattern of the session: the file's channels when given, else the
/// virtual subject's own pattern; decisions every Ts (seed 000 §2.3).
stim::PatternSettings session_pattern(const IsotonicConfig& config,
                                      const stim::PatternSettings* subject_pattern);

}  // namespace fesctl::sessions
