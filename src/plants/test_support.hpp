#pragma once
// Helpers shared by the plants tests: closed-loop-free runs of pattern + cyclist at the
// 50 ms stimulation rate, and a first-order output-error / ARX fit used to check the
// presets against seed 000 Tabelle 2 independently of the ident module.
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "fesctl/plants/virtual_cyclist.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::plants::test {

struct Trace {
  std::vector<double> t_s, pulse_width_us, cadence_rpm, true_cadence_rpm, angle_rad;
};

/// Pattern + cyclist at Ts = 50 ms for n samples with pulse width w(k).
inline Trace run_open_loop(const VirtualSubject& subject, int n, const std::function<double(int)>& w,
                           std::uint64_t seed, double start_rpm = 50.0,
                           const std::function<void(int, VirtualCyclist&)>& hook = {}) {
  VirtualCyclist cyclist(subject.cyclist, seed);
  stim::StimulationPattern pattern(subject.pattern);
  cyclist.start(0.0, start_rpm);
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses{};
  Trace tr;
  for (int k = 0; k < n; ++k) {
    if (hook) hook(k, cyclist);
    // Sample k: measure at t_k, then decide and apply u(k) for [t_k, t_k + Ts).
    const double width = w(k);
    tr.t_s.push_back(cyclist.time_s());
    tr.pulse_width_us.push_back(width);
    tr.cadence_rpm.push_back(cyclist.cadence_rpm());
    tr.true_cadence_rpm.push_back(cyclist.true_cadence_rpm());
    tr.angle_rad.push_back(cyclist.crank_angle_rad());
    pattern.decide(cyclist.crank_angle_rad(), cyclist.cadence_rpm(), width, pulses);
    cyclist.advance(0.05, pulses);
  }
  return tr;
}

inline double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double s = 0.0;
  for (std::size_t i = from; i < to; ++i) s += v[i];
  return s / static_cast<double>(to - from);
}

/// PRBS between mean - amplitude and mean + amplitude from a 9-bit maximum-length LFSR
/// (x^9 + x^5 + 1), each bit held `hold` samples.
inline std::vector<double> prbs(int n, double mean_us, double amplitude_us, int hold) {
  std::vector<double> u;
  unsigned lfsr = 0x1ff;
  while (static_cast<int>(u.size()) < n) {
    const unsigned bit = lfsr & 1u;
    const unsigned feedback = (lfsr ^ (lfsr >> 4)) & 1u;
    lfsr = (lfsr >> 1) | (feedback << 8);
    for (int h = 0; h < hold && static_cast<int>(u.size()) < n; ++h) {
      u.push_back(bit ? mean_us + amplitude_us : mean_us - amplitude_us);
    }
  }
  return u;
}

struct FirstOrderModel {
  double b0 = 0, f1 = 0;  ///< y = b0 q^-nk / (1 - f1 q^-1) u
  double dc_gain() const { return b0 / (1.0 - f1); }
  double time_constant_s(double Ts_s) const { return -Ts_s / std::log(f1); }
};

/// Removes a least-squares line from y and the mean from u (seed 000 §4.1: fatigue drift).
inline void detrend(std::vector<double>& u, std::vector<double>& y) {
  const std::size_t n = y.size();
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd Y(n);
  double um = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    X(i, 0) = 1.0;
    X(i, 1) = static_cast<double>(i);
    Y(i) = y[i];
    um += u[i];
  }
  um /= static_cast<double>(n);
  const Eigen::VectorXd line = X.colPivHouseholderQr().solve(Y);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] -= line(0) + line(1) * static_cast<double>(i);
    u[i] -= um;
  }
}

/// Output-error fit of b0 q^-nk/(1 - f1 q^-1): for each pole on a 1e-4 grid b0 is linear
/// least squares; the pole with the smallest simulation error wins (an exhaustive search,
/// independent of any optimiser).
inline FirstOrderModel fit_output_error(const std::vector<double>& u, const std::vector<double>& y, int nk) {
  FirstOrderModel best;
  double best_cost = 1e300;
  const std::size_t n = y.size();
  std::vector<double> x(n);
  for (double f = 0.85; f < 0.9995; f += 1e-4) {
    x[0] = 0.0;
    for (std::size_t i = 1; i < n; ++i) x[i] = f * x[i - 1] + (i >= static_cast<std::size_t>(nk) ? u[i - nk] : 0.0);
    double sxy = 0, sxx = 0;
    for (std::size_t i = 100; i < n; ++i) sxy += x[i] * y[i], sxx += x[i] * x[i];
    const double b = sxy / sxx;
    double cost = 0;
    for (std::size_t i = 100; i < n; ++i) cost += (y[i] - b * x[i]) * (y[i] - b * x[i]);
    if (cost < best_cost) best_cost = cost, best = {b, f};
  }
  return best;
}

/// Least-squares ARX fit y(k) = f1 y(k-1) + b0 u(k-nk) + e(k).
inline FirstOrderModel fit_arx(const std::vector<double>& u, const std::vector<double>& y, int nk) {
  const std::size_t n = y.size(), k0 = static_cast<std::size_t>(std::max(nk, 1));
  Eigen::MatrixXd A(n - k0, 2);
  Eigen::VectorXd b(n - k0);
  for (std::size_t i = k0; i < n; ++i) {
    A(i - k0, 0) = y[i - 1];
    A(i - k0, 1) = u[i - nk];
    b(i - k0) = y[i];
  }
  const Eigen::VectorXd th = A.colPivHouseholderQr().solve(b);
  return {th(1), th(0)};
}

}  // namespace fesctl::plants::test
