#pragma once
// Pre-processing before estimation: removal of the mean or of a straight line (the slow
// drift that muscle fatigue puts on cadence, Schauer et al. 2002 §3.2: "nachdem Mittelwerte und
// lineare Drift entfernt wurden"), applied to input and output alike.
#include <string>
#include <vector>

#include "fesctl/ident/dataset.hpp"

namespace fesctl::ident {

enum class Detrend { none, mean, linear };
std::string to_string(Detrend d);
/// "none", "mean", "linear"; throws naming the text otherwise.
Detrend parse_detrend(const std::string& text);

/// x(k) = offset + slope * k + residual(k), fitted by least squares over k = 0..N-1.
struct Trend {
  double offset = 0.0;
  double slope_per_sample = 0.0;
  double at(double k) const { return offset + slope_per_sample * k; }
};

Trend fit_trend(const std::vector<double>& x, Detrend mode);
std::vector<double> remove_trend(const std::vector<double>& x, const Trend& trend);

struct DetrendedDataset {
  Dataset data;
  Trend input_trend;
  Trend output_trend;
};
/// Removes the trend of each signal (fitted on this record).
DetrendedDataset detrend(const Dataset& data, Detrend mode);

}  // namespace fesctl::ident
