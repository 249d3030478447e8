#pragma once
// Run-time RST controller with a plug-in repetitive controller, structured (Schauer thesis
// (2.73)-(2.77)): the law of control::Rst for the combined polynomials, computed from the
// factors of RepetitiveRstLaw — short filters plus two taps of a delay line of N samples —
// instead of the dense (deg ~ N) polynomials. Same output as control::Rst on the dense
// polynomials of the same design (to rounding), including saturation and anti-windup
// (2.76)-(2.77), the input guard, reset() and set_parameters()' bumpless swap.
//
// Storage: one ring of the signals r, y, u, ū, e1, z1, z2 with capacity a power of two
// >= N_max + 2 kMaxTaps + 1, each sample written twice (slot and slot + capacity) so that
// every tap reads a contiguous run backwards without wrapping.
//
// Bumpless change of N (or of the whole law), set_law(): the new law takes over at the next
// step with the signal history the controller has — r, y, u, ū of the past samples — exactly
// as control::Rst::set_parameters keeps its histories. "Bumpless" means: the first output
// after the swap is the output the new law gives for the same past, with no re-initialised
// buffers (so no transient from zeros), and at a steady state y = r, u = u_ss of a loop with
// integral action and unity gain every N keeps u = u_ss. The law is prepared off the
// real-time path (prepare_repetitive_rst_law); for another N of the same loop the swap only
// changes two delays; otherwise the stored e1, z1, z2 are recomputed from the stored r, y,
// u (O(capacity kMaxTaps), allocation-free).
#include <cstddef>
#include <vector>

#include "fesctl/control/repetitive_rst_law.hpp"

namespace fesctl::control {

class RepetitiveRst {
 public:
  /// Allocates the ring for periods up to max_period_samples (0: the law's N). Throws
  /// std::invalid_argument naming the value when the law does not fit or is not usable.
  explicit RepetitiveRst(const RepetitiveRstLaw& law, int max_period_samples = 0);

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
  double unsaturated_output() const noexcept { return at(v_, 0); }
  bool saturated() const noexcept { return saturated_; }
  std::size_t saturation_count() const noexcept { return saturation_count_; }
  std::size_t rejected_input_count() const noexcept { return rejected_inputs_; }
  int period_samples() const noexcept { return law_.period_samples; }
  int max_period_samples() const noexcept { return max_period_; }
  const RepetitiveRstLaw& law() const noexcept { return law_; }

 private:
  static bool usable(const RepetitiveRstLaw& law, int max_period) noexcept;
  double at(const double* s, std::size_t back) const noexcept { return s[(pos_ - back) & mask_]; }
  void put(double* s, std::size_t slot, double v) noexcept {
    s[slot] = v;
    s[slot + cap_] = v;
  }
  void recompute_signals() noexcept;

  RepetitiveRstLaw law_;
  int max_period_;
  std::size_t cap_, mask_;
  std::size_t pos_ = 0;  // slot of the newest sample
  std::vector<double> ring_;
  double *r_, *y_, *u_, *v_, *e1_, *z1_, *z2_;  // into ring_, 2 cap_ each
  bool saturated_ = false;
  std::size_t saturation_count_ = 0;
  std::size_t rejected_inputs_ = 0;
};

}  // namespace fesctl::control
