#pragma once
// The intensity commands of the drop-foot session's loop runs (foot_rig.hpp). Both work in
// the normalised pulse width u in [0, 1] of Seel/Schauer/Raisch 2013 §3 and hand the loop
// u * full_scale_us; the loop calls them at every tick k = 0 .. periods (the value of the
// last tick is never applied: the loop stops there). The sample the loop reads at tick k
// is the pitch after period k (angle_rad of the sensor sample).
//
// Real-time contract: prepare() and pulse_width_us() allocate nothing and throw nothing
// (the buffers are sized at construction).
#include <cstddef>
#include <span>
#include <vector>

#include "fesctl/runtime/loop_interfaces.hpp"

namespace fesctl::sessions {

/// One ILC pass: a stride of `stance` + n_bar periods. The profile window u(1-phi) ..
/// u(n_bar-phi) starts phi ticks before the swing, at tick stance - phi, its last value
/// held until the swing ends. The sample read at tick stance + m is y(m), the pitch after
/// the m-th swing period; the swing ends at the first y(m) below the toe-contact curve
/// c(m) (§3), and stimulation is off from then on. The learner gets y(1..n_j), as in (1).
class IlcStrideCommand final : public runtime::IntensityCommand {
 public:
  /// toe_contact_curve: c(1..n_bar); full_scale_us: pulse width of normalised u = 1.
  IlcStrideCommand(std::vector<double> toe_contact_curve, double full_scale_us);
  /// profile: u(1-phi) .. u(n_bar-phi), n_bar samples (the caller keeps it alive).
  void prepare(std::span<const double> profile, int stance_samples, int phase_lead) noexcept;
  double pulse_width_us(const runtime::CommandInputs& in) noexcept override;
  /// y(1..n_j) measured so far.
  std::span<const double> measured() const noexcept { return {measured_.data(), count_}; }
  /// Ticks of the stride: stance + n_bar periods.
  int periods() const noexcept { return stance_ + static_cast<int>(contact_.size()); }

 private:
  std::vector<double> contact_;
  double full_scale_us_;
  std::span<const double> profile_;
  std::vector<double> measured_;
  std::size_t count_ = 0;
  int stance_ = 0;
  int phi_ = 0;
  int k_ = 0;
  bool touched_ = false;
};

/// A recorded open-loop sequence (the identification profiles of §4): applies u(k) at
/// tick k and keeps the pairs (u(k), y after period k) for the fit.
class RecordedSequenceCommand final : public runtime::IntensityCommand {
 public:
  RecordedSequenceCommand(std::size_t capacity, double full_scale_us);
  /// The sequence to apply (the caller keeps it alive; at most `capacity` values).
  void prepare(std::span<const double> u) noexcept;
  double pulse_width_us(const runtime::CommandInputs& in) noexcept override;
  std::span<const double> applied_u() const noexcept { return {u_.data(), count_}; }
  std::span<const double> measured() const noexcept { return {y_.data(), count_}; }
  int periods() const noexcept { return static_cast<int>(sequence_.size()); }

 private:
  std::vector<double> u_, y_;
  double full_scale_us_;
  std::span<const double> sequence_;
  std::size_t count_ = 0;
  std::size_t k_ = 0;
};

}  // namespace fesctl::sessions
