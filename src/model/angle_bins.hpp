#pragma once
// A signal averaged over the cycles of a periodic phase angle: the samples are sorted
// into equal bins of the wrapped angle and each bin gives the mean and the sample standard
// deviation over the cycles (e.g. cadence against crank angle, thesis §4.6.2 Fig. 4.17,
// mean ± one standard deviation as a 68 % band).
#include <cstddef>
#include <span>
#include <vector>

namespace fesctl::model {

struct AngleBins {
  std::vector<double> centre_rad;  ///< bin centres in [0, 2 pi)
  std::vector<double> mean;
  std::vector<double> std_dev;     ///< sample standard deviation (n - 1); 0 for a bin of one sample
  std::vector<std::size_t> count;  ///< samples in each bin
};

/// Bins y by angle_rad (wrapped into [0, 2 pi); bin b holds [b, b + 1) * 2 pi / bins).
/// Throws std::invalid_argument for bins < 1, sizes that differ, a non-finite sample, or
/// an empty bin (naming it: too many bins for the record).
AngleBins bin_by_angle(std::span<const double> angle_rad, std::span<const double> y, int bins);

/// Number of whole and partial turns the angle covers: its unwrapped span / 2 pi, where
/// each step between samples is taken as the shortest way round (|step| < pi).
double revolutions_covered(std::span<const double> angle_rad);

}  // namespace fesctl::model
