#pragma once
// Run-time RST controller with anti-windup (Schauer thesis §2.5):
//
//   A_aw ū(k) = T r(k) - S y(k) + (A_aw - R) u(k),   u(k) = sat(ū(k))          (2.76)-(2.77)
//
// i.e. ū(k) = sum t_i r(k-i) - sum s_i y(k-i) + sum_{i>=1} (a_i - r_i) u(k-i) - sum_{i>=1} a_i ū(k-i)
// with R and A_aw monic. While u stays inside [u_min, u_max] this is R u = T r - S y (2.69).
//
// Built once from a design (all buffers allocated in the constructor, sized for the largest
// polynomial it will ever hold), then step() each sample: no allocation, no exception.
// Non-finite r or y are counted and the last output is held. set_parameters() swaps the
// coefficients between two samples and keeps the signal histories, so a redesign (the
// self-tuning controller of §6.4 redesigns every crank cycle) changes u without a bump: at a
// steady state y = r, u = u_ss any design with integral action and unity gain keeps u = u_ss.
#include <cstddef>
#include <span>
#include <vector>

#include "fesctl/design/rst_polynomials.hpp"

namespace fesctl::control {

class Rst {
 public:
  /// Throws std::invalid_argument (RstPolynomials::validate) for a bad controller, or when
  /// max_coefficients is smaller than the longest polynomial. max_coefficients = 0 sizes the
  /// buffers for this controller only.
  explicit Rst(const design::RstPolynomials& p, std::size_t max_coefficients = 0);

  /// One sample: u(k) from r(k) and y(k). noexcept, allocation-free.
  double step(double r, double y) noexcept;

  /// Bumpless coefficient change (cheap checks only: monic R and A_aw, finite coefficients,
  /// u_min < u_max, sizes within capacity). Returns false and keeps the old controller on failure.
  bool set_parameters(const design::RstPolynomials& p) noexcept;
  /// The same from coefficient lists (lowest power of q^-1 first): a redesign inside the loop
  /// (§6.4, once per crank revolution) builds no polynomial and so allocates nothing.
  bool set_coefficients(std::span<const double> R, std::span<const double> S, std::span<const double> T,
                        std::span<const double> A_aw, double u_min, double u_max) noexcept;

  /// Fills the histories with a steady state (r, y, u = ū = u0): starting from a manual output
  /// u0 without a bump.
  void reset(double u0 = 0.0, double r0 = 0.0, double y0 = 0.0) noexcept;

  double output() const noexcept { return u_hist_[0]; }
  double unsaturated_output() const noexcept { return v_hist_[0]; }
  bool saturated() const noexcept { return saturated_; }
  std::size_t saturation_count() const noexcept { return saturation_count_; }
  std::size_t rejected_input_count() const noexcept { return rejected_inputs_; }
  std::size_t capacity() const noexcept { return capacity_; }
  double u_min() const noexcept { return u_min_; }
  double u_max() const noexcept { return u_max_; }

 private:
  bool load(const design::RstPolynomials& p) noexcept;
  bool load(std::span<const double> R, std::span<const double> S, std::span<const double> T,
            std::span<const double> A_aw, double u_min, double u_max) noexcept;
  static void push(std::vector<double>& h, double v) noexcept;

  std::size_t capacity_;
  std::size_t nR_ = 0, nS_ = 0, nT_ = 0, nA_ = 0;
  std::vector<double> R_, S_, T_, Aaw_;
  std::vector<double> r_hist_, y_hist_, u_hist_, v_hist_;  // [i] = value at k - i
  double u_min_, u_max_;
  bool saturated_ = false;
  std::size_t saturation_count_ = 0;
  std::size_t rejected_inputs_ = 0;
};

}  // namespace fesctl::control
