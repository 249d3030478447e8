#pragma once
// One-sided amplitude/power spectrum of a uniformly sampled record after removing its mean
// and a linear drift by least squares (thesis §4.6.2 Fig. 4.18: the cadence spectrum, with
// peaks at once and twice the cadence frequency), and the search for a spectral peak.
//
// Scaling: with X_k the DFT of the detrended record (rectangular window, N samples),
// amplitude_k = 2 |X_k| / N (|X_0| / N and, for even N, |X_{N/2}| / N), so a sinusoid
// A cos(w t) whose frequency lies on a bin shows amplitude A there; power_k =
// amplitude_k^2 / 2 is the bin's share of the mean square (Parseval: the powers sum to
// the record's variance after detrending).
#include <cstddef>
#include <span>
#include <vector>

namespace fesctl::model {

struct Periodogram {
  double Ts_s = 0.0;
  std::vector<double> omega_rad_s;  ///< bin frequencies k 2 pi / (N Ts), k = 0 .. N/2
  std::vector<double> amplitude;    ///< in the unit of the signal
  std::vector<double> power;        ///< in the unit squared
};

/// Throws std::invalid_argument for Ts_s <= 0 or non-finite, fewer than 4 samples, or a
/// non-finite sample (naming its index).
Periodogram detrended_periodogram(std::span<const double> y, double Ts_s);

struct SpectralPeak {
  double omega_rad_s = 0.0;  ///< frequency of the largest bin in the searched band
  std::size_t bin = 0;
  double bin_amplitude = 0.0;  ///< amplitude of that bin alone
  /// sqrt of twice the power summed over the bin and `spread` bins each side: the
  /// amplitude of a sinusoid between bins, whose power leaks into its neighbours.
  double amplitude = 0.0;
  /// True when the bin is a local maximum (larger than both neighbours), i.e. not just
  /// the band's edge on the flank of another peak.
  bool local_maximum = false;
};

/// The largest bin with omega_lo_rad_s <= omega <= omega_hi_rad_s (bin 0 excluded). Throws
/// std::invalid_argument when the band holds no bin.
SpectralPeak largest_peak(const Periodogram& p, double omega_lo_rad_s, double omega_hi_rad_s, int spread = 2);

}  // namespace fesctl::model
