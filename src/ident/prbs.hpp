#pragma once
// Pseudo-random binary test signals (Schauer thesis §5.7.2: period 2000 samples, constant for
// at least 50 samples after each transition, mean 40 %, amplitude 10 %; §6.3.3 Test PRBS).
//
// A maximum-length sequence from an n-bit Fibonacci shift register (period 2^n - 1 bits)
// is mapped to mean +- amplitude, each bit held for hold_samples samples. n is the smallest
// register with (2^n - 1) hold_samples >= period_samples; the held sequence is cut to
// period_samples and repeated until samples are filled. Every run of equal values is then
// at least hold_samples long (except possibly at a period's seam).
//
// Spectrum: a held random binary signal with hold H has the power spectrum
//   Phi(omega) ~ amplitude^2 H Ts sinc^2(omega H Ts / 2),
// flat at low frequency and 3 dB down at omega_3dB = 2.7831 / (H Ts) (sinc^2(x) = 1/2 at
// x = 1.39156); it excites a plant well when omega_3dB exceeds the plant's bandwidth.
#include <cstdint>
#include <vector>

namespace fesctl::ident {

struct PrbsOptions {
  int samples = 2000;
  int hold_samples = 1;
  double mean = 0.0;
  double amplitude = 1.0;
  /// 0 means period = samples.
  int period_samples = 0;
  /// Initial register state (nonzero after masking to n bits); different seeds give
  /// shifted versions of the same sequence.
  std::uint32_t seed = 1;
  void validate() const;
};

std::vector<double> prbs(const PrbsOptions& options);

/// Bits of the maximum-length sequence of an n-bit register (2 <= n <= 20), one period.
std::vector<int> maximum_length_sequence(int register_bits, std::uint32_t seed = 1);

struct SpectrumCheck {
  double theoretical_bandwidth_rad_s = 0.0;  ///< 2.7831 / (H Ts)
  double measured_bandwidth_rad_s = 0.0;     ///< first -3 dB crossing of the Welch spectrum
  double required_bandwidth_rad_s = 0.0;
  bool passed = false;                       ///< measured >= required
  std::vector<double> omega_rad_s;           ///< Welch frequency grid
  std::vector<double> power;                 ///< Welch power spectral density
};

/// Welch spectrum (Hann window, segments of segment_samples, 50 % overlap) of u, and the
/// bandwidth it excites compared with required_bandwidth_rad_s (e.g. the plant's).
SpectrumCheck check_spectrum(const std::vector<double>& u, double Ts_s, int hold_samples,
                             double required_bandwidth_rad_s, int segment_samples = 512);

}  // namespace fesctl::ident
