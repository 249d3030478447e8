#pragma once
// Frequency response of a discrete model on a grid of angular frequencies (rad/s):
// G(e^{j omega Ts}) with magnitude, dB and the continuous phase: the sum of the phases of
// the delay, the gain sign and each root factor (1 - r q^-1), each continuous in omega, so
// the phase is right on any grid (no unwrapping). Frequencies above pi/Ts are rejected.
#include <vector>

#include "fesctl/model/transfer_function.hpp"

namespace fesctl::model {

struct FrequencyPoint {
  double omega_rad_s = 0.0;
  Complex response;
  double magnitude = 0.0;
  double magnitude_db = 0.0;
  double phase_deg = 0.0;  ///< continuous phase, in (-180, 180] at omega = 0 (0 for a positive dc gain)
};

/// Throws std::invalid_argument naming the value when a frequency is negative, above pi/Ts
/// or not increasing.
std::vector<FrequencyPoint> frequency_response(const TransferFunction& G, const std::vector<double>& omegas_rad_s);

/// The complex response G(e^{j omega Ts}) alone (what Octave's freqresp returns), without
/// magnitude, dB and phase; the same grid checks as frequency_response.
std::vector<Complex> frequency_response_values(const TransferFunction& G,
                                               const std::vector<double>& omegas_rad_s);

/// n logarithmically spaced frequencies from omega_min to omega_max (both > 0, n >= 2).
std::vector<double> log_frequency_grid(double omega_min_rad_s, double omega_max_rad_s, int n);

}  // namespace fesctl::model
