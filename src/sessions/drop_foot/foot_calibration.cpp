#include "fesctl/sessions/drop_foot/foot_calibration.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::sessions {

CalibratedFootStimulator::CalibratedFootStimulator(devices::Stimulator& device,
                                                   const FootCalibration& calibration, double full_scale_us)
    : device_(device), calibration_(calibration), full_scale_us_(full_scale_us) {
  if (!(calibration.pulse_width_max_us > calibration.pulse_width_min_us)) {
    throw std::invalid_argument(
        fmt::format("calibration.pulse_width_max_us = {}: must be above pulse_width_min_us = {}",
                    calibration.pulse_width_max_us, calibration.pulse_width_min_us));
  }
}

double CalibratedFootStimulator::pulse_width_us(double u) const noexcept {
  if (!(u > 0.0)) return 0.0;
  const double span = calibration_.pulse_width_max_us - calibration_.pulse_width_min_us;
  return calibration_.pulse_width_min_us + std::min(u, 1.0) * span;
}

void CalibratedFootStimulator::update(std::span<const devices::ChannelPulse> pulses) noexcept {
  const std::size_t n = std::min(pulses.size(), out_.size());
  for (std::size_t i = 0; i < n; ++i) out_[i] = {};
  if (n > 0) {
    const double pw = pulse_width_us(pulses[0].pulse_width_us / full_scale_us_);
    out_[0] = {pw > 0.0 ? calibration_.current_mA : 0.0, pw, pulses[0].mode};
  }
  device_.update(std::span<const devices::ChannelPulse>(out_.data(), n));
}

NormalisedPitchInput::NormalisedPitchInput(devices::PitchSensor& sensor, double pitch_min_deg,
                                           double pitch_max_deg)
    : sensor_(sensor), pitch_min_deg_(pitch_min_deg), span_deg_(pitch_max_deg - pitch_min_deg) {
  if (!(span_deg_ > 0.0)) {
    throw std::invalid_argument(fmt::format("geometry.pitch_max_deg = {}: must be above pitch_min_deg = {}",
                                            pitch_max_deg, pitch_min_deg));
  }
}

devices::CrankSample NormalisedPitchInput::read() noexcept {
  const devices::PitchSample p = sensor_.read();
  devices::CrankSample s;
  s.t_s = p.t_s;
  s.angle_rad = (p.pitch_deg - pitch_min_deg_) / span_deg_;  // normalised y (§3), not radians
  s.valid = p.valid;
  s.sequence = p.sequence;
  return s;
}

}  // namespace fesctl::sessions
