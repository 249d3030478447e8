#pragma once
// The full-pass condition of Seel/Schauer/Raisch 2013 §2.2 and its footnote 3. A pass is
// cut at the first sample where the output falls below the toe-contact curve c (< r). With
//
//   Delta   = min_k ( r(k) - c(k+1) )          the smallest step from r onto c
//   delta_y = largest one-sample change of y   (limited by the plant and the Q bandwidth)
//
// delta_y < Delta together with gamma < 1 (5) gives, by (6), the full pass length and an
// arbitrarily small ||e_j||_1 in finitely many passes: once ||H_n e_j||_1 < Delta -
// delta_y, the pass cannot stop at n + 1.
//
// The printed definition is delta_y = max_k (y(k+1) - y(k)), the largest *rise*. The
// footnote's proof needs the largest *fall*: y(n+1) >= y(n) - delta_y > r(n) - Delta >=
// c(n+1). We trust the proof: the condition uses the fall; the rise is reported too.
//
// Two values of delta_y: from a record (the measured passes, noise included) and a bound
// from the lifted model P (3) and the Q filter: y = P Q w for every pre-filter vector w of
// (1) inside the input range [u_min, u_max]; the largest change of the row difference
// d_k = (PQ)(k+1, :) - (PQ)(k, :) over that box is sum_l max(d_kl u_max, d_kl u_min). The
// plant-only bound (every u in the range, Q ignored) is reported beside it.
//
// The footnote's argument holds sample by sample too: with delta_k the bound on the fall
// from sample k to k+1, the pass cannot stop at n + 1 once |e(n)| < r(n) - c(n+1) -
// delta_n, so min_k (r(k) - c(k+1) - delta_k) > 0 (with gamma < 1) suffices. It is implied
// by delta_y < Delta and is sharper where the largest fall and the smallest gap lie at
// different samples (the end of the swing, where the row-normalised Q's edge rows fall
// less); holds_by_bound() uses it. The bound is noise-free: a record adds the sensor noise.
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace fesctl::ilc {

/// Largest one-sample rise and fall of a signal (both >= 0 when the signal is constant).
struct OutputSteps {
  double rise = 0.0;  ///< max_k y(k+1) - y(k), as printed in §2.2
  double fall = 0.0;  ///< max_k y(k) - y(k+1), what the proof of footnote 3 uses
};

/// Delta = min_k (r(k) - c(k+1)), k = 1 .. n-1, and the (1-based) k of the minimum.
struct PassMargin {
  double delta = 0.0;
  int sample = 0;
};

/// Throws std::invalid_argument when r and c differ in length or are shorter than 2.
PassMargin pass_margin(std::span<const double> reference, std::span<const double> toe_contact);

/// The per-sample fall bound delta_k, k = 1 .. n-1 (max of them = output_step_bound().fall).
std::vector<double> output_fall_bound_per_sample(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q,
                                                 double u_min, double u_max);

/// The steps of each pass in `passes` (each y(1..n_j)); passes shorter than 2 add nothing.
OutputSteps record_output_steps(const std::vector<std::vector<double>>& passes);

/// The bound on the steps of y = P Q w over w in [u_min, u_max]^n (pass Q = I for the
/// plant alone). Throws std::invalid_argument for non-square or mismatched P, Q or
/// u_max < u_min.
OutputSteps output_step_bound(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q, double u_min, double u_max);

struct FullPassCondition {
  int pass_length = 0;
  PassMargin margin;
  double gamma = 0.0;                 ///< (5) of the L used
  OutputSteps bound;                  ///< from P and Q
  OutputSteps bound_plant_only;       ///< from P alone (Q = I)
  std::optional<OutputSteps> record;  ///< from measured passes, when given
  /// min_k (r(k) - c(k+1) - delta_k) with the per-sample fall bound, and its (1-based) k
  double margin_after_fall = 0.0;
  int margin_after_fall_sample = 0;
  /// The uniform form of footnote 3: delta_y (fall bound) < Delta, and gamma < 1.
  bool holds_uniformly_by_bound() const { return bound.fall < margin.delta && gamma < 1.0; }
  /// The per-sample form (implied by the uniform one): margin_after_fall > 0, gamma < 1.
  bool holds_by_bound() const { return margin_after_fall > 0.0 && gamma < 1.0; }
  /// The same with delta_y from the record; empty without one.
  std::optional<bool> holds_by_record() const;
  /// "pass_length", "Delta", "Delta_sample", "gamma", "delta_y_bound_fall",
  /// "delta_y_bound_rise", "delta_y_plant_only_fall", "delta_y_plant_only_rise",
  /// "margin_after_fall", "margin_after_fall_sample", "holds_uniformly_by_bound",
  /// "holds_by_bound", and with a record "delta_y_record_fall", "delta_y_record_rise",
  /// "holds_by_record".
  nlohmann::json to_json() const;
};

/// Everything above for one design. `passes` may be empty (no record).
FullPassCondition full_pass_condition(const Eigen::MatrixXd& P, const Eigen::MatrixXd& L,
                                      const Eigen::MatrixXd& Q, std::span<const double> reference,
                                      std::span<const double> toe_contact,
                                      const std::vector<std::vector<double>>& passes, double u_min = 0.0,
                                      double u_max = 1.0);

}  // namespace fesctl::ilc
