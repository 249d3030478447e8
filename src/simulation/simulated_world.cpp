#include "fesctl/simulation/simulated_world.hpp"

#include <algorithm>

namespace fesctl::simulation {

SimulatedWorld::SimulatedWorld(plants::VirtualCyclist cyclist) : cyclist_(std::move(cyclist)) {}

void SimulatedWorld::advance_to(double t_s) noexcept {
  const double dt = t_s - cyclist_.time_s();
  if (!(dt > 1e-12)) return;
  if (have_pending_) {
    cyclist_.advance(dt, pending_);
    clear_pulses();
  } else {
    cyclist_.advance(dt);
  }
  ++sequence_;
}

void SimulatedWorld::set_pulses(std::span<const devices::ChannelPulse> pulses) noexcept {
  pending_.fill(devices::ChannelPulse{});
  const std::size_t n = std::min(pulses.size(), pending_.size());
  std::copy_n(pulses.begin(), n, pending_.begin());
  have_pending_ = true;
}

void SimulatedWorld::clear_pulses() noexcept {
  pending_.fill(devices::ChannelPulse{});
  have_pending_ = false;
}

}  // namespace fesctl::simulation
