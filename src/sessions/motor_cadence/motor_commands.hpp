#pragma once
// The motor commands of the customised cadence controller session (ErgometerRig's
// MotorCommand, called every 20 ms): a recorded duty-cycle sequence (Test PRBS) and the RST
// controller whose plug-in repetitive part is switched on at a given time (Test C).
// duty_percent() allocates and throws nothing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "fesctl/control/repetitive_rst.hpp"
#include "fesctl/control/rst.hpp"
#include "fesctl/design/rst_polynomials.hpp"
#include "fesctl/sessions/common/ergometer_rig.hpp"

namespace fesctl::sessions {

/// One value per call, then the last one held.
class DutySequence final : public MotorCommand {
 public:
  explicit DutySequence(std::vector<double> duty_percent) : duty_(std::move(duty_percent)) {}
  double duty_percent(double, double, double) noexcept override {
    if (duty_.empty()) return 0.0;
    const double u = duty_[std::min(i_, duty_.size() - 1)];
    ++i_;
    return u;
  }

 private:
  std::vector<double> duty_;
  std::size_t i_ = 0;
};

/// The feedback RST (2.70)-(2.72) until switch_on_s, then feedback + plug-in (2.73)-(2.75):
/// set_parameters() swaps the coefficients and keeps the histories (bumpless).
class SwitchedRst final : public MotorCommand {
 public:
  SwitchedRst(const design::RstPolynomials& feedback, const design::RstPolynomials& with_repetitive,
              double switch_on_s)
      : rst_(feedback, std::max({feedback.R.coeffs().size(), feedback.S.coeffs().size(),
                                 feedback.T.coeffs().size(), feedback.A_aw.coeffs().size(),
                                 with_repetitive.R.coeffs().size(), with_repetitive.S.coeffs().size(),
                                 with_repetitive.T.coeffs().size(), with_repetitive.A_aw.coeffs().size()})),
        with_repetitive_(with_repetitive),
        switch_on_s_(switch_on_s) {}
  /// Starts from a steady state (duty u0 at the reference): no bump at the first sample.
  void reset(double u0, double r0, double y0) noexcept { rst_.reset(u0, r0, y0); }
  double duty_percent(double t_s, double reference_rpm, double cadence_rpm) noexcept override {
    if (!switched_ && t_s >= switch_on_s_) switched_ = rst_.set_parameters(with_repetitive_);
    return rst_.step(reference_rpm, cadence_rpm);
  }
  bool switched() const noexcept { return switched_; }

 private:
  control::Rst rst_;
  design::RstPolynomials with_repetitive_;
  double switch_on_s_;
  bool switched_ = false;
};

/// N of (5.33): floor(1 / (omega_r t_s)), omega_r in revolutions per second.
inline int period_samples_5_33(double reference_rpm, double Ts_s) noexcept {
  return static_cast<int>(std::floor(1.0 / (reference_rpm / 60.0 * Ts_s) + 1e-9));
}

/// Feedback + plug-in, structured (control::RepetitiveRst), whose plug-in follows the
/// reference cadence: when the reference changes, N of (5.33) changes and the law for the new
/// N (the delays only: control::repetitive_rst_law_for_period) is swapped in before the step,
/// keeping the histories (set_law, bumpless). The delay line is sized in the constructor for
/// the largest N allowed, so the redesign allocates nothing; an N beyond it, or too short for
/// causality, keeps the old law and is counted.
class PeriodTrackingRepetitive final : public MotorCommand {
 public:
  PeriodTrackingRepetitive(const control::RepetitiveRstLaw& law, int max_period_samples, double Ts_s,
                           double reference_rpm)
      : base_(law), rst_(law, max_period_samples), Ts_s_(Ts_s), reference_rpm_(reference_rpm) {}
  void reset(double u0, double r0, double y0) noexcept { rst_.reset(u0, r0, y0); }
  double duty_percent(double, double reference_rpm, double cadence_rpm) noexcept override {
    if (reference_rpm != reference_rpm_) {
      reference_rpm_ = reference_rpm;
      const auto t0 = std::chrono::steady_clock::now();
      const std::optional<control::RepetitiveRstLaw> law =
          control::repetitive_rst_law_for_period(base_, period_samples_5_33(reference_rpm, Ts_s_));
      const bool swapped = law && rst_.set_law(*law);
      last_redesign_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (swapped) {
        ++redesigns_;
      } else {
        ++refused_;
      }
    }
    return rst_.step(reference_rpm, cadence_rpm);
  }
  int period_samples() const noexcept { return rst_.period_samples(); }
  int redesigns() const noexcept { return redesigns_; }
  int refused() const noexcept { return refused_; }
  /// Wall time of the last redesign and swap (steady_clock), seconds.
  double last_redesign_s() const noexcept { return last_redesign_s_; }

 private:
  control::RepetitiveRstLaw base_;
  control::RepetitiveRst rst_;
  double Ts_s_;
  double reference_rpm_;
  int redesigns_ = 0, refused_ = 0;
  double last_redesign_s_ = 0.0;
};

}  // namespace fesctl::sessions
