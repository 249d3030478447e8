#include "fesctl/model/periodogram.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fesctl::model {

Periodogram detrended_periodogram(std::span<const double> y, double Ts_s) {
  if (!std::isfinite(Ts_s) || !(Ts_s > 0.0))
    throw std::invalid_argument("periodogram: sample time " + std::to_string(Ts_s) + " s must be positive");
  const std::size_t n = y.size();
  if (n < 4) throw std::invalid_argument("periodogram: " + std::to_string(n) + " samples, need at least 4");
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(y[k]))
      throw std::invalid_argument("periodogram: sample " + std::to_string(k) + " is not finite");
  // least-squares line c0 + c1 (k - kbar): with centred k the two normal equations decouple
  const double kbar = 0.5 * static_cast<double>(n - 1);
  double mean = 0.0, sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 0; k < n; ++k) mean += y[k];
  mean /= static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double dk = static_cast<double>(k) - kbar;
    sxy += dk * (y[k] - mean);
    sxx += dk * dk;
  }
  const double slope = sxy / sxx;
  std::vector<double> r(n);
  for (std::size_t k = 0; k < n; ++k) r[k] = y[k] - mean - slope * (static_cast<double>(k) - kbar);
  // direct DFT through a table of the N roots of unity (records are a few thousand samples)
  std::vector<double> c(n), s(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    c[k] = std::cos(a);
    s[k] = std::sin(a);
  }
  Periodogram p;
  p.Ts_s = Ts_s;
  const std::size_t bins = n / 2 + 1;
  p.omega_rad_s.resize(bins);
  p.amplitude.resize(bins);
  p.power.resize(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    double re = 0.0, im = 0.0;
    std::size_t idx = 0;  // (b * k) mod n
    for (std::size_t k = 0; k < n; ++k) {
      re += r[k] * c[idx];
      im -= r[k] * s[idx];
      idx += b;
      if (idx >= n) idx -= n;
    }
    const bool edge = b == 0 || 2 * b == n;  // DC and Nyquist have no mirror bin
    p.omega_rad_s[b] = 2.0 * std::numbers::pi * static_cast<double>(b) / (static_cast<double>(n) * Ts_s);
    p.amplitude[b] = (edge ? 1.0 : 2.0) * std::hypot(re, im) / static_cast<double>(n);
    p.power[b] = edge ? p.amplitude[b] * p.amplitude[b] : 0.5 * p.amplitude[b] * p.amplitude[b];
  }
  return p;
}

SpectralPeak largest_peak(const Periodogram& p, double omega_lo_rad_s, double omega_hi_rad_s, int spread) {
  const std::size_t bins = p.power.size();
  std::size_t best = 0;
  for (std::size_t b = 1; b < bins; ++b) {
    if (p.omega_rad_s[b] < omega_lo_rad_s || p.omega_rad_s[b] > omega_hi_rad_s) continue;
    if (best == 0 || p.power[b] > p.power[best]) best = b;
  }
  if (best == 0)
    throw std::invalid_argument("spectral peak: no frequency bin between " + std::to_string(omega_lo_rad_s) +
                                " and " + std::to_string(omega_hi_rad_s) + " rad/s");
  SpectralPeak peak;
  peak.bin = best;
  peak.omega_rad_s = p.omega_rad_s[best];
  peak.bin_amplitude = p.amplitude[best];
  const std::size_t w = static_cast<std::size_t>(std::max(spread, 0));
  const std::size_t first = best > w ? best - w : 1;
  const std::size_t last = std::min(bins - 1, best + w);
  double sum = 0.0;
  for (std::size_t b = first; b <= last; ++b) sum += p.power[b];
  peak.amplitude = std::sqrt(2.0 * sum);
  peak.local_maximum =
      p.power[best] > p.power[best - 1] && (best + 1 >= bins || p.power[best] > p.power[best + 1]);
  return peak;
}

}  // namespace fesctl::model
