#pragma once
// A single-input single-output experiment record: input u(k) and output y(k) sampled
// every Ts_s seconds (k = 0..N-1), with the signals' names and units. Identification
// works on these; the sample time travels with the data (architecture.md).
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace fesctl::ident {

/// Name and unit of one recorded signal, e.g. {"pulse_width", "us"} or {"cadence", "rpm"}.
struct SignalInfo {
  std::string name;
  std::string unit;
};

class Dataset {
 public:
  /// Throws std::invalid_argument when u and y differ in length, hold fewer than 2
  /// samples, hold NaN/Inf (the message names signal, sample index and value), or when
  /// Ts_s is not a positive finite number.
  Dataset(std::vector<double> u, std::vector<double> y, double Ts_s,
          SignalInfo input = {"u", ""}, SignalInfo output = {"y", ""});

  const std::vector<double>& u() const { return u_; }
  const std::vector<double>& y() const { return y_; }
  double Ts_s() const { return Ts_s_; }
  std::size_t size() const { return u_.size(); }
  const SignalInfo& input() const { return input_; }
  const SignalInfo& output() const { return output_; }
  /// Duration N * Ts_s in seconds.
  double duration_s() const { return static_cast<double>(size()) * Ts_s_; }

  /// Samples [begin, end). Throws when the range is empty or out of bounds.
  Dataset slice(std::size_t begin, std::size_t end) const;
  /// Copy without the first round(seconds / Ts_s) samples: removes a start-up transient
  /// (Schauer thesis §5.7.3 cuts off the first second before identification).
  Dataset without_transient(double seconds) const;
  /// (estimation, validation): the last round(fraction * N) samples validate, the rest
  /// estimate. fraction in (0, 1); both parts keep at least 2 samples.
  std::pair<Dataset, Dataset> split(double validation_fraction) const;

 private:
  std::vector<double> u_;
  std::vector<double> y_;
  double Ts_s_;
  SignalInfo input_;
  SignalInfo output_;
};

}  // namespace fesctl::ident
