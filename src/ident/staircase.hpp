#pragma once
// Ramp and step-staircase inputs for threshold tests (Schauer thesis §6.4.3 Test T: the pulse
// width is raised in steps until an active torque appears; Schauer et al. 2000 §2.1 apply a
// pulse-width ramp to find the operating range).
#include <vector>

namespace fesctl::ident {

struct StaircaseOptions {
  double start = 0.0;        ///< first level
  double step = 10.0;        ///< level increment (may be negative)
  int levels = 10;           ///< number of levels, start .. start + (levels-1) step
  int hold_samples = 100;    ///< samples per level
  int ramp_samples = 0;      ///< linear transition into each new level (0: a jump)
  void validate() const;
};

/// levels * hold_samples samples; level i occupies samples [i H, (i+1) H), its first
/// ramp_samples rising linearly from the previous level.
std::vector<double> staircase(const StaircaseOptions& options);

/// samples values from `from` to `to` inclusive, linearly spaced (samples >= 2).
std::vector<double> ramp(double from, double to, int samples);

}  // namespace fesctl::ident
