#pragma once
// The simulated world: a virtual cyclist (plants/) on the trainer, and the pulses the
// simulated stimulator has sent. Time only moves when the runtime's clock asks it to
// (advance_to), so a session runs as fast as the machine allows and is reproducible for a
// given seed; the simulated devices (stimulator, ergometer, dial) are thin views of it and
// implement the same interfaces as the hardware drivers (devices/).
//
// Causality as on hardware: pulses sent at tick k are applied from t_k on, the crank
// sample read at t_{k+1} is the result of simulating [t_k, t_{k+1}) under them.
// advance_to() allocates nothing and throws nothing.
#include <array>
#include <cstdint>
#include <span>

#include "fesctl/devices/stimulator.hpp"
#include "fesctl/plants/virtual_cyclist.hpp"

namespace fesctl::simulation {

class SimulatedWorld {
 public:
  explicit SimulatedWorld(plants::VirtualCyclist cyclist);

  plants::VirtualCyclist& cyclist() noexcept { return cyclist_; }
  const plants::VirtualCyclist& cyclist() const noexcept { return cyclist_; }
  double time_s() const noexcept { return cyclist_.time_s(); }

  /// Simulates up to t_s (no-op if t_s is not in the future). The pulses set since the
  /// last advance fire once at its start; afterwards the muscles get no new pulse until
  /// the stimulator sends again (each update() is one pulse per channel, thesis §5.5).
  void advance_to(double t_s) noexcept;
  /// Pulses to fire at the next advance (index = channel).
  void set_pulses(std::span<const devices::ChannelPulse> pulses) noexcept;
  /// Withdraws pulses not yet fired (stop of stimulation).
  void clear_pulses() noexcept;
  /// Increments whenever simulated time moved on (a new sensor sample exists).
  std::uint32_t sample_sequence() const noexcept { return sequence_; }
  /// The pulse waiting to fire on a channel (zero when none).
  const devices::ChannelPulse& pending_pulse(int channel) const noexcept { return pending_[channel]; }

 private:
  plants::VirtualCyclist cyclist_;
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> pending_{};
  bool have_pending_ = false;
  std::uint32_t sequence_ = 0;
};

}  // namespace fesctl::simulation
