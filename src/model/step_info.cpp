#include "fesctl/model/step_info.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesctl::model {

void StepInfoOptions::validate() const {
  if (!(rise_low >= 0.0 && rise_low < rise_high)) {
    throw std::invalid_argument("StepInfoOptions: rise_low = " + std::to_string(rise_low) +
                                " must lie in [0, rise_high)");
  }
  if (!(rise_high <= 1.0)) {
    throw std::invalid_argument("StepInfoOptions: rise_high = " + std::to_string(rise_high) + " must be <= 1");
  }
  if (!(settling_fraction > 0.0 && settling_fraction < 1.0)) {
    throw std::invalid_argument("StepInfoOptions: settling_fraction = " + std::to_string(settling_fraction) +
                                " must lie in (0, 1)");
  }
}

namespace {

// First time the signal s(k) (normalised so that it rises towards 1) reaches level,
// interpolated linearly between samples; negative when it never does.
double crossing_time(const std::vector<double>& s, double level, double Ts) {
  if (s[0] >= level) return 0.0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (s[k] >= level) {
      const double frac = (level - s[k - 1]) / (s[k] - s[k - 1]);
      return (static_cast<double>(k - 1) + frac) * Ts;
    }
  }
  return -1.0;
}

}  // namespace

StepInfo step_info(const std::vector<double>& y, double Ts_s, double y_final, const StepInfoOptions& options) {
  options.validate();
  if (y.empty()) throw std::invalid_argument("step_info: empty response");
  if (!std::isfinite(Ts_s) || !(Ts_s > 0.0)) {
    throw std::invalid_argument("step_info: Ts_s = " + std::to_string(Ts_s) + " must be positive");
  }
  if (!std::isfinite(y_final) || y_final == 0.0) {
    throw std::invalid_argument("step_info: y_final = " + std::to_string(y_final) + " must be finite and non-zero");
  }
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (!std::isfinite(y[k])) throw std::invalid_argument("step_info: sample y[" + std::to_string(k) + "] is not finite");
  }
  // Normalise: s = y / y_final rises from 0 towards 1 whatever the sign of the gain.
  std::vector<double> s(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) s[k] = y[k] / y_final;

  StepInfo info;
  info.y_final = y_final;
  const double t_low = crossing_time(s, options.rise_low, Ts_s);
  const double t_high = crossing_time(s, options.rise_high, Ts_s);
  if (t_low < 0.0 || t_high < 0.0) {
    std::ostringstream os;
    os << "step_info: the response never reaches " << 100.0 * options.rise_high << " % of y_final = " << y_final
       << " within " << y.size() << " samples";
    throw std::invalid_argument(os.str());
  }
  info.rise_time_s = t_high - t_low;

  // Settling: last sample outside the band, then interpolate the entry into the band.
  const double band = options.settling_fraction;
  std::size_t last_out = y.size();
  for (std::size_t k = y.size(); k-- > 0;) {
    if (std::abs(s[k] - 1.0) > band) {
      last_out = k;
      break;
    }
  }
  if (last_out == y.size()) {
    info.settling_time_s = 0.0;
    info.settled = true;
  } else if (last_out + 1 == y.size()) {
    info.settling_time_s = static_cast<double>(last_out) * Ts_s;
    info.settled = false;
  } else {
    const double e0 = std::abs(s[last_out] - 1.0), e1 = std::abs(s[last_out + 1] - 1.0);
    const double frac = e0 > e1 ? (e0 - band) / (e0 - e1) : 1.0;
    info.settling_time_s = (static_cast<double>(last_out) + frac) * Ts_s;
    info.settled = true;
  }

  const auto max_it = std::max_element(s.begin(), s.end());
  const auto min_it = std::min_element(s.begin(), s.end());
  const std::size_t k_peak = static_cast<std::size_t>(max_it - s.begin());
  info.peak = y[k_peak];
  info.peak_time_s = static_cast<double>(k_peak) * Ts_s;
  info.overshoot_pct = std::max(0.0, 100.0 * (*max_it - 1.0));
  info.undershoot_pct = std::max(0.0, -100.0 * *min_it);
  return info;
}

double dominant_time_constant_s(const TransferFunction& G) {
  double r = 0.0;
  for (const poly::Complex& p : G.poles()) r = std::max(r, std::abs(p));
  if (r == 0.0) return 0.0;
  if (r >= 1.0) {
    throw std::domain_error("dominant_time_constant_s: pole of modulus " + std::to_string(r) +
                            " is not inside the unit circle");
  }
  return -G.Ts_s() / std::log(r);
}

int step_horizon(const TransferFunction& G, int max_samples) {
  const double tau = dominant_time_constant_s(G);
  const double n = 12.0 * tau / G.Ts_s() + G.nk() + G.B().size() + G.A().size() + 20.0;
  return static_cast<int>(std::min<double>(std::ceil(n), max_samples));
}

StepInfo step_info(const TransferFunction& G, const StepInfoOptions& options, int max_samples) {
  options.validate();
  if (!G.is_stable()) throw std::domain_error("step_info: the model is not stable (A = " + G.A().to_string() + ")");
  const double gain = G.dc_gain();
  const int n = step_horizon(G, max_samples);
  return step_info(G.step_response(n), G.Ts_s(), gain, options);
}

}  // namespace fesctl::model
