#pragma once
// Run-time RST controller with a plug-in repetitive controller, structured (Schauer thesis
// (2.73)-(2.77)): the law of control::Rst for the combined polynomials, computed from the
// factors of RepetitiveRstLaw — short filters plus two taps of a delay line of N samples —
// instead of the dense (deg ~ N) polynomials. Same output as control::Rst on the dense
// polynomials of the same design (to rounding), including saturation and anti-windup
// (2.76)-(2.77), the input guard, reset() and set_parameters()' bumpless swap.
//
// Storage: one ring of the signals r, y, u, u - ū, e1, w, z2 with capacity a power of two
// >= N_max + 2.5 kMaxTaps + 1, each sample written twice (slot and slot + capacity) so that
// every tap reads a contiguous run backwards without wrapping. Each filter is split into its
// newest tap c_0 and the taps on past samples; the past taps run reversed and zero-padded to a
// multiple of 4 in four independent accumulators (the padding multiplies finite stored samples
// by 0, so it changes nothing). The step first sums everything that does not depend on r(k),
// y(k) and then adds the few newest-sample terms, so the path from y(k) to u(k) is a handful of
// operations, not a chain of ~40 dependent additions.
#include <cstddef>
#include <vector>

#include "fesctl/control/repetitive_rst_law.hpp"

namespace fesctl::control {

class RepetitiveRst {
 public:
  /// Allocates the ring for periods up to max_period_samples (0: the law's N). Throws
  /// std::invalid_argument naming the value when the law does not fit or is not usable.
  explicit RepetitiveRst(const RepetitiveRstLaw& law, int max_period_samples = 0);
  // The signal pointers point into ring_: a copy would share the original's ring.
  RepetitiveRst(const RepetitiveRst&) = delete;
  RepetitiveRst& operator=(const RepetitiveRst&) = delete;

  /// One sample: u(k) from r(k) and y(k). noexcept, allocation-free. Non-finite r or y are
  /// counted and the last output is held (the sample leaves no trace in the histories).
  double step(double r, double y) noexcept;

  /// Swaps in a prepared law before the next step (see the header comment). Returns false and
  /// keeps the old law when it does not fit (N > max_period_samples, bad delays or limits,
  /// non-finite coefficients). noexcept, allocation-free.
  bool set_law(const RepetitiveRstLaw& law) noexcept;

  /// Fills the histories with a steady state (r, y, u = ū = u0), as control::Rst::reset.
  void reset(double u0 = 0.0, double r0 = 0.0, double y0 = 0.0) noexcept;

  double output() const noexcept { return at(u_, 0); }
  double unsaturated_output() const noexcept { return v_last_; }
  bool saturated() const noexcept { return saturated_; }
  std::size_t saturation_count() const noexcept { return saturation_count_; }
  std::size_t rejected_input_count() const noexcept { return rejected_inputs_; }
  int period_samples() const noexcept { return law_.period_samples; }
  int max_period_samples() const noexcept { return max_period_; }
  const RepetitiveRstLaw& law() const noexcept { return law_; }

 private:
  /// A filter as the step runs it: c0 and the past taps reversed and zero-padded,
  /// rev[w - i] = c[i] for i = 1 .. n - 1.
  struct RunFilter {
    double c0 = 0.0;
    RepetitiveRstLaw::Taps rev{};
    std::size_t width = 0;  // multiple of 4, >= n - 1
  };
  static RunFilter runnable(const RepetitiveRstLaw::Filter& f) noexcept;
  /// sum_{i >= 1} c_i s(k - i), with s(k - i) at newest[-i].
  static double past(const RunFilter& f, const double* newest) noexcept;
  static double apply(const RunFilter& f, const double* newest) noexcept {
    return f.c0 * newest[0] + past(f, newest);
  }
  void load(const RepetitiveRstLaw& law) noexcept;
  static bool usable(const RepetitiveRstLaw& law, int max_period) noexcept;
  double at(const double* s, std::size_t back) const noexcept { return s[(pos_ - back) & mask_]; }
  void put(double* s, std::size_t slot, double v) noexcept {
    s[slot] = v;
    s[slot + cap_] = v;
  }
  void recompute_signals() noexcept;

  RepetitiveRstLaw law_;
  RunFilter t1_, s1_, bp_, g_, a_, z2e_;
  int max_period_;
  std::size_t cap_, mask_;
  std::size_t pos_ = 0;  // slot of the newest sample
  std::vector<double> ring_;
  double *r_, *y_, *u_, *du_, *e1_, *w_, *z2_;  // into ring_, 2 cap_ each; du = u - ū
  double v_last_ = 0.0;
  bool saturated_ = false;
  std::size_t saturation_count_ = 0;
  std::size_t rejected_inputs_ = 0;
};

}  // namespace fesctl::control
