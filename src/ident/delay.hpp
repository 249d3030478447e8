#pragma once
// Input delay nk by correlation analysis (Schauer et al. 2002 §4.1 found nk = 3 this way):
// the input is prewhitened by a long AR filter L fitted to it, L u = eps_u, and the same
// filter applied to the output, so that the cross-correlation
//   r(k) = sum_t eps_u(t) (L y)(t + k) / sqrt(sum eps_u^2 sum (L y)^2)
// is proportional to the impulse response g_k (Ljung §6.1). nk is the first lag whose |r|
// exceeds both the confidence bound z/sqrt(N) (white-noise hypothesis g_k = 0) and
// relative_threshold * max |r| (guards against a chance crossing before the true delay).
#include <vector>

#include "fesctl/ident/dataset.hpp"

namespace fesctl::ident {

struct DelayOptions {
  int max_delay = 20;             ///< largest lag examined
  int prewhitening_order = 10;    ///< AR order of L
  double confidence = 0.999;      ///< of the bound z/sqrt(N)
  double relative_threshold = 0.2;
  void validate() const;
};

struct DelayEstimate {
  int nk = 0;
  std::vector<double> correlation;  ///< r(0..max_delay)
  double bound = 0.0;
};

/// Throws std::invalid_argument when no lag is significant (names the largest |r|) or the
/// record is too short for the options.
DelayEstimate estimate_delay(const Dataset& data, const DelayOptions& options = {});

}  // namespace fesctl::ident
