#include "fesctl/simulation/knee_closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesctl::simulation {

KneeLoopRecord run_knee_closed_loop(plants::VirtualKnee& knee, control::Rst& controller,
                                    std::span<const double> reference,
                                    std::span<const double> external_moment_Nm,
                                    const std::function<void(const KneeLoopRecord&)>& after_sample) {
  if (reference.empty() ||
      (!external_moment_Nm.empty() && external_moment_Nm.size() != reference.size())) {
    std::ostringstream os;
    os << "run_knee_closed_loop: reference has " << reference.size()
       << " samples, external_moment_Nm " << external_moment_Nm.size();
    throw std::invalid_argument(os.str());
  }
  const plants::KneeParameters& p = knee.parameters();
  const double u0 = plants::knee_equilibrium_pulse_width_us(p, reference[0], knee.state().fitness);
  knee.settle_at(u0);
  controller.reset(u0, reference[0], knee.measured_angle());
  KneeLoopRecord rec;
  rec.Ts_s = p.Ts_s;
  const std::size_t n = reference.size();
  rec.reference.reserve(n);
  rec.angle.reserve(n);
  rec.pulse_width_us.reserve(n);
  rec.external_moment_Nm.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double y = knee.measured_angle();
    const double u = controller.step(reference[k], y);
    if (controller.saturated()) ++rec.saturated_samples;
    const double m = external_moment_Nm.empty() ? 0.0 : external_moment_Nm[k];
    knee.step(u, m);
    rec.reference.push_back(reference[k]);
    rec.angle.push_back(y);
    rec.pulse_width_us.push_back(knee.applied_pulse_width_us());
    rec.external_moment_Nm.push_back(m);
    if (after_sample) after_sample(rec);
  }
  return rec;
}

KneeOscillation knee_oscillation(const KneeLoopRecord& record, double begin_s, double end_s) {
  const auto n = record.angle.size();
  const auto b = static_cast<std::size_t>(std::max(0.0, std::round(begin_s / record.Ts_s)));
  const auto e = std::min(n, static_cast<std::size_t>(std::max(0.0, std::round(end_s / record.Ts_s))));
  if (e < b + 4) {
    std::ostringstream os;
    os << "knee_oscillation: window [" << begin_s << ", " << end_s << ") s holds fewer than 4 of "
       << n << " samples";
    throw std::invalid_argument(os.str());
  }
  auto p2p = [&](std::size_t from, std::size_t to) {
    const auto [lo, hi] = std::minmax_element(record.angle.begin() + static_cast<std::ptrdiff_t>(from),
                                              record.angle.begin() + static_cast<std::ptrdiff_t>(to));
    return *hi - *lo;
  };
  const std::size_t mid = b + (e - b) / 2;
  KneeOscillation o;
  o.peak_to_peak = p2p(b, e);
  const double first = p2p(b, mid);
  o.growth = first > 0.0 ? p2p(mid, e) / first : 0.0;
  double sum = 0.0;
  for (std::size_t k = b; k < e; ++k) {
    const double err = record.reference[k] - record.angle[k];
    sum += err * err;
  }
  o.rms_error = std::sqrt(sum / static_cast<double>(e - b));
  return o;
}

}  // namespace fesctl::simulation
