#include "fesctl/simulation/fault_injecting_devices.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace fesctl::simulation {

FaultInjectingStimulator::FaultInjectingStimulator(std::shared_ptr<devices::Stimulator> inner,
                                                   std::function<double()> now_s, PulseLimits limits)
    : inner_(std::move(inner)), now_s_(std::move(now_s)), limits_(limits) {}

void FaultInjectingStimulator::start(const devices::ChannelListConfig& config) {
  config_ = config;
  link_pulled_ = false;
  last_stimulating_s_ = -1.0;
  beyond_limits_ = 0;
  received_ = 0;
  inner_->start(config);
  started_at_s_ = now_s_();
  started_ = true;
}

void FaultInjectingStimulator::update(std::span<const devices::ChannelPulse> pulses) noexcept {
  if (link_pulled_) return;
  bool stimulates = false;
  for (std::size_t ch = 0; ch < pulses.size() && ch < config_.active.size(); ++ch) {
    if (!config_.active[ch]) continue;
    const devices::ChannelPulse& p = pulses[ch];
    ++received_;
    const bool finite = std::isfinite(p.pulse_width_us) && std::isfinite(p.current_mA);
    if (!finite || p.pulse_width_us < 0.0 || p.current_mA < 0.0 ||
        p.pulse_width_us > limits_.max_pulse_width_us || p.current_mA > limits_.max_current_mA) {
      ++beyond_limits_;
    }
    stimulates = stimulates || !finite || (p.pulse_width_us > 0.0 && p.current_mA > 0.0);
  }
  if (stimulates) last_stimulating_s_ = now_s_();
  inner_->update(pulses);
}

void FaultInjectingStimulator::stop() noexcept {
  if (!link_pulled_) inner_->stop();
}

devices::StimulatorStatus FaultInjectingStimulator::status() const noexcept {
  devices::StimulatorStatus s = inner_->status();
  if (link_pulled_ && s.fault == devices::StimulatorFault::none) {
    s.fault = devices::StimulatorFault::link_lost;
    std::snprintf(s.fault_detail.data(), s.fault_detail.size(), "%s", "link pulled (fault injection)");
  }
  return s;
}

FaultInjectingErgometer::FaultInjectingErgometer(std::shared_ptr<devices::Ergometer> inner)
    : inner_(std::move(inner)) {}

devices::CrankSample FaultInjectingErgometer::read() noexcept {
  devices::CrankSample s = inner_->read();
  switch (fault_) {
    case SensorFault::none:
      break;
    case SensorFault::dropout:
      s.valid = false;
      break;
    case SensorFault::stale:
      return last_;  // the sample of the read before injection
    case SensorFault::spasm:
      s.torque_Nm += value_;
      break;
    case SensorFault::cadence:
      s.cadence_rpm = value_;
      break;
  }
  last_ = s;
  return s;
}

}  // namespace fesctl::simulation
