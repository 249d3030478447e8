#include "fesctl/ident/preprocess.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::ident {

std::string to_string(Detrend d) {
  switch (d) {
    case Detrend::none: return "none";
    case Detrend::mean: return "mean";
    case Detrend::linear: return "linear";
  }
  return "?";
}

Detrend parse_detrend(const std::string& text) {
  if (text == "none") return Detrend::none;
  if (text == "mean") return Detrend::mean;
  if (text == "linear") return Detrend::linear;
  throw std::invalid_argument(
      fmt::format("unknown detrend mode '{}' (expected none, mean or linear)", text));
}

Trend fit_trend(const std::vector<double>& x, Detrend mode) {
  Trend t;
  if (mode == Detrend::none || x.empty()) return t;
  const double n = static_cast<double>(x.size());
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= n;
  if (mode == Detrend::mean || x.size() < 2) {
    t.offset = mean;
    return t;
  }
  // Centred time index keeps the normal equations well conditioned.
  const double kbar = 0.5 * (n - 1.0);
  double sxy = 0.0;
  double sxx = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double dk = static_cast<double>(k) - kbar;
    sxy += dk * (x[k] - mean);
    sxx += dk * dk;
  }
  t.slope_per_sample = sxy / sxx;
  t.offset = mean - t.slope_per_sample * kbar;
  return t;
}

std::vector<double> remove_trend(const std::vector<double>& x, const Trend& trend) {
  std::vector<double> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) out[k] = x[k] - trend.at(static_cast<double>(k));
  return out;
}

DetrendedDataset detrend(const Dataset& data, Detrend mode) {
  const Trend tu = fit_trend(data.u(), mode);
  const Trend ty = fit_trend(data.y(), mode);
  return {Dataset(remove_trend(data.u(), tu), remove_trend(data.y(), ty), data.Ts_s(), data.input(),
                  data.output()),
          tu, ty};
}

}  // namespace fesctl::ident
