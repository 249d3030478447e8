#pragma once
// Q filters for the law (1), Seel/Schauer/Raisch 2013 §4.
//
// The zero-phase low-pass Q: a unit impulse is filtered forwards and backwards with a
// digital Butterworth low-pass (2nd order, 5 Hz at 50 Hz in the seed), giving the
// symmetric impulse response
//
//   q(d) = sum_{k >= 0} h(k) h(k + |d|)        (h: causal Butterworth impulse response)
//
// whose spectrum |H(e^{jw})|^2 is real and non-negative (no phase shift, Bristow et al.
// 2006; Elci et al. 2002), and Q(i, l) = q(i - l) is the symmetric Toeplitz matrix.
// Truncating q to the pass means the rows near both ends sum to less than one (their DC
// gain is below 1); QEdge::row_normalised rescales every row to sum one instead, which
// keeps constant profiles unchanged but breaks the symmetry.
#include <vector>

#include <Eigen/Dense>

namespace fesctl::ilc {

/// Digital Butterworth low-pass by the bilinear transform with pre-warping (the
/// design of Octave/Matlab butter(order, cutoff/(fs/2))). b and a are lowest power of
/// q^-1 first, a[0] = 1, DC gain 1.
struct DigitalFilter {
  std::vector<double> b;
  std::vector<double> a;
};
/// Throws for order < 1 or a cutoff outside (0, sample_rate/2).
DigitalFilter butterworth_lowpass(int order, double cutoff_hz, double sample_rate_hz);

/// The first `count` samples of the impulse response of b/a.
std::vector<double> impulse_response(const DigitalFilter& filter, int count);

/// q(0), q(1), ..., q(max_lag) of the forward-backward filtered impulse, with the causal
/// response summed until its tail is below 1e-15 of its peak.
std::vector<double> zero_phase_impulse_response(const DigitalFilter& filter, int max_lag);

enum class QEdge { truncated, row_normalised };

struct QFilterOptions {
  int order = 2;
  double cutoff_hz = 5.0;
  double sample_rate_hz = 50.0;
  QEdge edge = QEdge::truncated;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// Q = I (no filtering; Theorem 1 holds exactly).
Eigen::MatrixXd identity_q_filter(int pass_length);
/// The zero-phase Butterworth Q (pass_length x pass_length).
Eigen::MatrixXd zero_phase_q_filter(int pass_length, const QFilterOptions& options = {});

}  // namespace fesctl::ilc
