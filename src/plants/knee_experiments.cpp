#include "fesctl/plants/knee_experiments.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesctl::plants {

KneeRecord run_knee_open_loop(VirtualKnee& knee, std::span<const double> pulse_width_us,
                              std::span<const double> external_moment_Nm) {
  if (!external_moment_Nm.empty() && external_moment_Nm.size() != pulse_width_us.size()) {
    std::ostringstream os;
    os << "run_knee_open_loop: external_moment_Nm has " << external_moment_Nm.size()
       << " samples, pulse_width_us " << pulse_width_us.size();
    throw std::invalid_argument(os.str());
  }
  KneeRecord rec;
  rec.Ts_s = knee.parameters().Ts_s;
  const std::size_t n = pulse_width_us.size();
  rec.pulse_width_us.reserve(n);
  rec.external_moment_Nm.reserve(n);
  rec.angle.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double m = external_moment_Nm.empty() ? 0.0 : external_moment_Nm[k];
    rec.angle.push_back(knee.measured_angle());
    knee.step(pulse_width_us[k], m);
    rec.pulse_width_us.push_back(knee.applied_pulse_width_us());
    rec.external_moment_Nm.push_back(m);
  }
  return rec;
}

KneeRecord run_knee_ramp(VirtualKnee& knee, double duration_s) {
  const KneeParameters& p = knee.parameters();
  if (!(std::isfinite(duration_s) && duration_s >= 10.0 * p.Ts_s)) {
    std::ostringstream os;
    os << "run_knee_ramp: duration_s = " << duration_s << ": must be at least 10 samples";
    throw std::invalid_argument(os.str());
  }
  const auto n = static_cast<std::size_t>(std::lround(duration_s / p.Ts_s));
  std::vector<double> pw(n);
  for (std::size_t k = 0; k < n; ++k) {
    pw[k] = p.max_pulse_width_us * static_cast<double>(k) / static_cast<double>(n - 1);
  }
  return run_knee_open_loop(knee, pw);
}

KneeOperatingPoint knee_operating_point_from_ramp(const KneeRecord& ramp, double angle) {
  // y(k + 1) is the first reading after u(k) was applied.
  for (std::size_t k = 0; k + 1 < ramp.angle.size(); ++k) {
    if (ramp.angle[k + 1] >= angle) return {angle, ramp.pulse_width_us[k]};
  }
  std::ostringstream os;
  os << "knee operating point: angle = " << angle << ": the ramp never reaches it";
  throw std::invalid_argument(os.str());
}

KneeRecord run_knee_prbs(VirtualKnee& knee, double operating_pulse_width_us,
                         std::span<const double> prbs_pulse_width_us, double settle_s) {
  knee.settle_at(operating_pulse_width_us);
  const auto settle = static_cast<std::size_t>(std::lround(settle_s / knee.parameters().Ts_s));
  std::vector<double> hold(settle, operating_pulse_width_us);
  run_knee_open_loop(knee, hold);
  return run_knee_open_loop(knee, prbs_pulse_width_us);
}

}  // namespace fesctl::plants
