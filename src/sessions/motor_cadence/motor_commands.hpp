#pragma once
// The motor commands of the customised cadence controller session (ErgometerRig's
// MotorCommand, called every 20 ms): a recorded duty-cycle sequence (Test PRBS) and the RST
// controller whose plug-in repetitive part is switched on at a given time (Test C).
// duty_percent() allocates and throws nothing.
#include <algorithm>
#include <cstddef>
#include <vector>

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

}  // namespace fesctl::sessions
