#pragma once
// Step-response metrics as MATLAB's stepinfo defines them (python-control uses the same):
//
//   rise time       time from 10 % to 90 % of the step y_final - y_init, each crossing
//                   located by linear interpolation between samples;
//   settling time   first time after which |y - y_final| stays within 2 % of
//                   |y_final - y_init|; the crossing into the band is interpolated
//                   between the last sample outside and the next one;
//   overshoot       100 (y_peak - y_final) / |y_final - y_init| when positive, else 0;
//   undershoot      100 (y_init - y_min) / |y_final - y_init| for a response that first
//                   moves against the final value (non-minimum phase), else 0.
//
// Times are measured from k = 0 (the sample at which the step is applied): t_k = k Ts.
#include <vector>

#include "fesctl/model/transfer_function.hpp"

namespace fesctl::model {

struct StepInfoOptions {
  double rise_low = 0.1;            ///< lower rise-time level (fraction of the step)
  double rise_high = 0.9;           ///< upper rise-time level
  double settling_fraction = 0.02;  ///< settling band (fraction of the step)
  /// Throws std::invalid_argument naming the field when 0 <= low < high <= 1 or
  /// 0 < settling_fraction < 1 is violated.
  void validate() const;
};

struct StepInfo {
  double rise_time_s = 0.0;
  double settling_time_s = 0.0;
  double overshoot_pct = 0.0;
  double undershoot_pct = 0.0;
  double peak = 0.0;         ///< max |y| (signed value of the extreme sample)
  double peak_time_s = 0.0;
  double y_final = 0.0;
  bool settled = false;      ///< false when the samples end outside the settling band
};

/// Metrics of a sampled step response y (y[k] at t = k Ts_s) towards y_final; y_init is
/// taken as 0 (a step from rest). Throws on empty y, Ts_s <= 0, non-finite samples, or a
/// response that never crosses the rise levels (rise time is then undefined).
StepInfo step_info(const std::vector<double>& y, double Ts_s, double y_final, const StepInfoOptions& options = {});

/// Step response of a stable G simulated long enough to settle (until 12 time constants of
/// the slowest pole, at least 20 samples past the delay, at most max_samples), y_final =
/// dc gain. Throws std::domain_error for an unstable or integrating G.
StepInfo step_info(const TransferFunction& G, const StepInfoOptions& options = {}, int max_samples = 1000000);

/// Number of samples step_info(G) simulates.
int step_horizon(const TransferFunction& G, int max_samples = 1000000);

/// Dominant (slowest) time constant -Ts / ln |p| of the pole of largest modulus; 0 for a
/// model without poles (FIR). Throws std::domain_error when that pole has |p| >= 1.
double dominant_time_constant_s(const TransferFunction& G);

}  // namespace fesctl::model
