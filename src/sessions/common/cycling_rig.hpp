#pragma once
// The rig of the cycling sessions: the devices of the session, the runtime loop, the
// recorder, the motor spin-up before each trial and the operator stop, built once and used
// by every trial of a session. The loop code is the same whether the devices are the
// simulated ones (a virtual cyclist from plants/, the world advanced by the loop's clock)
// or hardware.
//
// Resistances of a trial are multiples of the trainer's nominal resistance (the load of
// the identification trial); the rig turns them into device units.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "fesctl/devices/stimulator.hpp"
#include "fesctl/runtime/cadence_loop.hpp"
#include "fesctl/runtime/safety_supervisor.hpp"
#include "fesctl/runtime/stim_pattern_adapter.hpp"
#include "fesctl/sessions/common/session_devices.hpp"
#include "fesctl/sessions/common/trial_record.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::sessions {

struct CyclingRigSettings {
  double Ts_s = 0.05;                  ///< stimulation and controller period
  double stimulation_frequency_Hz = 20.0;
  runtime::SafetyLimits safety;
  double initial_cadence_rpm = 50.0;   ///< the crank is brought up to speed before a trial
  double spin_up_timeout_s = 15.0;     ///< hardware: longest motor spin-up
  double nominal_resistance = 1.0;     ///< trainer units per resistance factor 1.0
};

class CyclingRig {
 public:
  /// Builds the loop on `devices` (kept by reference: they outlive the rig) with the
  /// stimulation pattern `pattern` (the link's latency is added to every channel's); the
  /// pattern, RehaStim channel-list and channel-limit checks happen here, before any
  /// stimulation. Throws std::invalid_argument naming the offending value.
  CyclingRig(SessionDevices& devices, stim::PatternSettings pattern, const CyclingRigSettings& settings,
             std::string log_dir, const std::atomic<bool>* stop_flag = nullptr);

  /// Runs one trial: resistance_factor multiplies the nominal resistance. The signals are
  /// journalled to <log_dir>/<name>.csv (flushed every second) and <name>.mat.
  TrialRecord run_trial(const std::string& name, runtime::IntensityCommand& command,
                        const runtime::StepSchedule& reference_rpm,
                        const runtime::StepSchedule& resistance_factor, double duration_s);

  double nominal_resistance() const { return settings_.nominal_resistance; }
  const stim::PatternSettings& pattern_settings() const { return pattern_->settings(); }
  bool simulated() const { return devices_.simulated(); }
  /// Latency the devices' link adds (Stimulator::delivery_latency_s + the crank sample's
  /// age), included in every channel's pattern latency; 0 in simulation.
  double link_latency_s() const { return link_latency_s_; }
  /// The virtual cyclist (simulation only), e.g. for the fatigue state in the report.
  const simulation::SimulatedWorld* world() const { return devices_.world.get(); }

  /// Hardware: the ergometer's motor drives the legs at the initial cadence (passive
  /// mode) until the measured cadence has stayed within 3 rpm of it for 0.5 s, then frees
  /// the crank (isotonic) -- on a MOTOmed what the simulation's start() does at once.
  /// Never throws: after spin_up_timeout_s (or an operator stop, or an ergometer fault)
  /// it frees the crank anyway, returns false, and the trial's supervisor decides.
  bool spin_up(double resistance, double& elapsed_s);

 private:
  SessionDevices& devices_;
  CyclingRigSettings settings_;
  std::string log_dir_;
  const std::atomic<bool>* stop_flag_ = nullptr;
  std::unique_ptr<stim::StimulationPattern> pattern_;
  std::unique_ptr<runtime::StimPatternAdapter> adapter_;
  std::unique_ptr<runtime::CadenceLoop> loop_;
  devices::ChannelListConfig channel_config_;
  std::vector<double> currents_mA_;
  double link_latency_s_ = 0.0;
  int channel_count_ = 0;
};

/// The channel list of a pattern: main period t1 = 1/f; the inter-pulse period t2 is the
/// larger of the default and what (5.30) t2 >= 1.5 ms * max(n_chA, n_chB) asks of the
/// RehaStim for these channels (6 channels: 4 on module A -> t2 = 6 ms); with single
/// pulses (5.31) t1 >= t2 + 1.5 ms then holds for any t1 >= 7.5 ms. The RehaStim2 does not
/// use t2 for single pulses, the simulated stimulator not at all.
devices::ChannelListConfig channel_list_config(const stim::PatternSettings& settings, double frequency_Hz);

}  // namespace fesctl::sessions
