#include "fesctl/model/transfer_function.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesctl::model {

namespace {
std::string num_str(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}
}  // namespace

TransferFunction::TransferFunction(Polynomial num_B, Polynomial den_A, int nk, double Ts_s)
    : B_(std::move(num_B)), A_(std::move(den_A)), nk_(nk), Ts_s_(Ts_s) {
  if (!std::isfinite(Ts_s) || !(Ts_s > 0.0)) {
    throw std::invalid_argument("TransferFunction: sample time Ts_s = " + num_str(Ts_s) + " must be positive and finite");
  }
  if (nk < 0) throw std::invalid_argument("TransferFunction: delay nk = " + std::to_string(nk) + " must be >= 0");
  if (A_[0] == 0.0) {
    throw std::invalid_argument("TransferFunction: denominator A = " + A_.to_string() +
                                " has a_0 = 0 (not causal); move leading zeros of A into nk of B");
  }
  const double a0 = A_[0];
  if (a0 != 1.0) {
    A_ *= 1.0 / a0;
    B_ *= 1.0 / a0;
  }
}

Polynomial TransferFunction::delayed_numerator() const { return B_.shifted(nk_); }

Complex TransferFunction::frequency_response(double omega_rad_s) const {
  return delayed_numerator().at_frequency(omega_rad_s, Ts_s_) / A_.at_frequency(omega_rad_s, Ts_s_);
}

double TransferFunction::dc_gain() const {
  const double a1 = A_.sum();
  if (a1 == 0.0) {
    throw std::domain_error("TransferFunction::dc_gain: A(1) = 0 (integrating plant, A = " + A_.to_string() + ")");
  }
  return B_.sum() / a1;
}

std::vector<Complex> TransferFunction::poles() const { return A_.roots(); }
std::vector<Complex> TransferFunction::zeros() const { return B_.roots(); }

bool TransferFunction::is_stable() const {
  for (const Complex& p : poles()) {
    if (!(std::abs(p) < 1.0)) return false;
  }
  return true;
}

std::vector<double> TransferFunction::simulate(const std::vector<double>& u) const {
  // A y = q^-nk B u: y(k) = sum_i b_i u(k - nk - i) - sum_{i>=1} a_i y(k - i)   (2.1)
  const int n = static_cast<int>(u.size());
  std::vector<double> y(u.size(), 0.0);
  const int nb = B_.size(), na = A_.size();
  const double* b = B_.coeffs().data();  // unchecked access in the loop: the same sums in the same order
  const double* a = A_.coeffs().data();
  for (int k = 0; k < n; ++k) {
    double acc = 0.0;
    for (int i = 0; i < nb; ++i) {
      const int j = k - nk_ - i;
      if (j < 0) break;
      acc += b[i] * u[static_cast<std::size_t>(j)];
    }
    for (int i = 1; i < na; ++i) {
      const int j = k - i;
      if (j < 0) break;
      acc -= a[i] * y[static_cast<std::size_t>(j)];
    }
    y[static_cast<std::size_t>(k)] = acc;
  }
  return y;
}

std::vector<double> TransferFunction::step_response(int n) const {
  if (n < 0) throw std::invalid_argument("step_response: n = " + std::to_string(n) + " < 0");
  return simulate(std::vector<double>(static_cast<std::size_t>(n), 1.0));
}

std::vector<double> TransferFunction::impulse_response(int n) const {
  if (n < 0) throw std::invalid_argument("impulse_response: n = " + std::to_string(n) + " < 0");
  std::vector<double> u(static_cast<std::size_t>(n), 0.0);
  if (n > 0) u[0] = 1.0;
  return simulate(u);
}

}  // namespace fesctl::model
