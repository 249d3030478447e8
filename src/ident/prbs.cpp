#include "fesctl/ident/prbs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::ident {

namespace {
// Feedback taps (1-based stage numbers) of maximal-length Fibonacci LFSRs, 2..20 bits
// (Xilinx XAPP 052 table); the tests check each period is 2^n - 1.
std::vector<int> taps_for(int n) {
  switch (n) {
    case 2: return {2, 1};
    case 3: return {3, 2};
    case 4: return {4, 3};
    case 5: return {5, 3};
    case 6: return {6, 5};
    case 7: return {7, 6};
    case 8: return {8, 6, 5, 4};
    case 9: return {9, 5};
    case 10: return {10, 7};
    case 11: return {11, 9};
    case 12: return {12, 6, 4, 1};
    case 13: return {13, 4, 3, 1};
    case 14: return {14, 5, 3, 1};
    case 15: return {15, 14};
    case 16: return {16, 15, 13, 4};
    case 17: return {17, 14};
    case 18: return {18, 11};
    case 19: return {19, 6, 2, 1};
    case 20: return {20, 17};
    default: throw std::invalid_argument(fmt::format("prbs: register length {} outside 2..20 (a PRBS of more than 2^20 - 1 bits)", n));
  }
}
}  // namespace

void PrbsOptions::validate() const {
  if (samples < 2) throw std::invalid_argument(fmt::format("prbs: samples must be >= 2, got {}", samples));
  if (hold_samples < 1) {
    throw std::invalid_argument(fmt::format("prbs: hold_samples must be >= 1, got {}", hold_samples));
  }
  if (period_samples < 0) {
    throw std::invalid_argument(fmt::format("prbs: period_samples must be >= 0, got {}", period_samples));
  }
  const int period = period_samples == 0 ? samples : period_samples;
  if (period < 2 * hold_samples) {
    throw std::invalid_argument(fmt::format(
        "prbs: period {} holds fewer than 2 bits of {} samples; lower hold_samples", period, hold_samples));
  }
  if (!std::isfinite(mean)) throw std::invalid_argument(fmt::format("prbs: mean must be finite, got {}", mean));
  if (!std::isfinite(amplitude) || amplitude <= 0.0) {
    throw std::invalid_argument(fmt::format("prbs: amplitude must be positive, got {}", amplitude));
  }
}

std::vector<int> maximum_length_sequence(int n, std::uint32_t seed) {
  const std::vector<int> taps = taps_for(n);
  const std::uint32_t mask = (n == 32) ? 0xffffffffu : ((1u << n) - 1u);
  std::uint32_t state = seed & mask;
  if (state == 0) state = 1;
  const std::size_t period = (std::size_t{1} << n) - 1;
  std::vector<int> bits(period);
  for (std::size_t i = 0; i < period; ++i) {
    bits[i] = static_cast<int>(state & 1u);
    std::uint32_t fb = 0;
    for (int t : taps) fb ^= (state >> (n - t)) & 1u;
    state = ((state >> 1) | (fb << (n - 1))) & mask;
  }
  return bits;
}

std::vector<double> prbs(const PrbsOptions& o) {
  o.validate();
  const int period = o.period_samples == 0 ? o.samples : o.period_samples;
  const int bits_needed = (period + o.hold_samples - 1) / o.hold_samples;
  int n = 2;
  while (((1 << n) - 1) < bits_needed) ++n;
  const std::vector<int> mls = maximum_length_sequence(n, o.seed);
  std::vector<double> one_period(static_cast<std::size_t>(period));
  for (int k = 0; k < period; ++k) {
    const int bit = mls[static_cast<std::size_t>(k / o.hold_samples)];
    one_period[static_cast<std::size_t>(k)] = bit ? o.mean + o.amplitude : o.mean - o.amplitude;
  }
  std::vector<double> u(static_cast<std::size_t>(o.samples));
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = one_period[k % one_period.size()];
  return u;
}

SpectrumCheck check_spectrum(const std::vector<double>& u, double Ts_s, int hold, double required,
                             int seg) {
  if (!(Ts_s > 0.0)) throw std::invalid_argument(fmt::format("spectrum: Ts_s must be positive, got {}", Ts_s));
  if (hold < 1) throw std::invalid_argument(fmt::format("spectrum: hold must be >= 1, got {}", hold));
  if (seg < 16) throw std::invalid_argument(fmt::format("spectrum: segment_samples must be >= 16, got {}", seg));
  const std::size_t L = std::min<std::size_t>(static_cast<std::size_t>(seg), u.size());
  if (L < 16) throw std::invalid_argument(fmt::format("spectrum: {} samples are too few", u.size()));
  SpectrumCheck out;
  out.required_bandwidth_rad_s = required;
  out.theoretical_bandwidth_rad_s = 2.7831 / (hold * Ts_s);
  double mean = 0.0;
  for (double v : u) mean += v;
  mean /= static_cast<double>(u.size());
  std::vector<double> window(L);
  double wsum = 0.0;
  for (std::size_t i = 0; i < L; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(L));
    wsum += window[i] * window[i];
  }
  const std::size_t bins = L / 2;
  out.omega_rad_s.resize(bins);
  out.power.assign(bins, 0.0);
  std::vector<double> cos_table(L), sin_table(L);
  for (std::size_t m = 0; m < L; ++m) {
    cos_table[m] = std::cos(2.0 * std::numbers::pi * static_cast<double>(m) / static_cast<double>(L));
    sin_table[m] = std::sin(2.0 * std::numbers::pi * static_cast<double>(m) / static_cast<double>(L));
  }
  std::vector<double> x(L);
  int segments = 0;
  for (std::size_t start = 0; start + L <= u.size(); start += L / 2) {
    ++segments;
    for (std::size_t i = 0; i < L; ++i) x[i] = (u[start + i] - mean) * window[i];
    for (std::size_t f = 1; f <= bins; ++f) {
      double re = 0.0;
      double im = 0.0;
      for (std::size_t i = 0; i < L; ++i) {
        const std::size_t m = (f * i) % L;
        re += x[i] * cos_table[m];
        im -= x[i] * sin_table[m];
      }
      out.power[f - 1] += (re * re + im * im) * Ts_s / wsum;
    }
  }
  for (std::size_t f = 1; f <= bins; ++f) {
    out.power[f - 1] /= segments;
    out.omega_rad_s[f - 1] = 2.0 * std::numbers::pi * static_cast<double>(f) / (static_cast<double>(L) * Ts_s);
  }
  // Low-frequency level: mean of the lowest few bins; bandwidth: first bin below half of it.
  const std::size_t low = std::min<std::size_t>(3, bins);
  double level = 0.0;
  for (std::size_t i = 0; i < low; ++i) level += out.power[i];
  level /= static_cast<double>(low);
  out.measured_bandwidth_rad_s = out.omega_rad_s.back();
  for (std::size_t i = 0; i < bins; ++i) {
    if (out.power[i] < 0.5 * level) {
      out.measured_bandwidth_rad_s = out.omega_rad_s[i];
      break;
    }
  }
  out.passed = out.measured_bandwidth_rad_s >= required;
  return out;
}

}  // namespace fesctl::ident
