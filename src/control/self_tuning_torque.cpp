#include "fesctl/control/self_tuning_torque.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fesctl/base/checks.hpp"

namespace fesctl::control {

namespace {

ident::RlsOptions rls_options(const SelfTuningTorqueSettings& s) {
  ident::RlsOptions o;
  o.parameters = 1;
  o.forgetting_factor = s.forgetting_factor;
  o.initial_covariance = s.initial_covariance;
  o.initial_theta = {s.initial_gain_Nm_per_us};
  o.max_covariance_trace = s.max_covariance;
  return o;
}

const SelfTuningTorqueSettings& validated(const SelfTuningTorqueSettings& s) {
  s.validate();
  return s;
}

design::RstPolynomials initial_rst(const SelfTuningTorqueSettings& s) {
  design::RstPolynomials p;
  p.R = poly::Polynomial{1.0, 0.0, 0.0};
  p.S = poly::Polynomial{0.0, 0.0};
  p.T = poly::Polynomial{0.0, 0.0};
  p.A_aw = poly::Polynomial{1.0};  // dead-beat windup observer (§6.4)
  p.u_min = s.threshold_us;
  p.u_max = s.max_pulse_width_us;
  return p;
}

}  // namespace

double rise_time_pole(double rise_time_samples) noexcept {
  return rise_time_samples > 0.0 ? std::exp(-1.0 / rise_time_samples) : 0.0;  // (2.55), Ts = 1 sample
}

bool design_torque_rst(double b, double a_r, double a_o, TorqueRst& out) noexcept {
  if (!std::isfinite(b) || !(b > 0.0)) return false;
  if (!(a_r >= 0.0 && a_r < 1.0) || !(a_o >= 0.0 && a_o < 1.0)) return false;
  const double c1 = -(a_r + a_o);
  const double c2 = a_r * a_o;
  const double s0 = (1.0 + c1 + c2) / (2.0 * b);
  const double r1 = 0.5 * (1.0 + c1 - c2);
  const double gamma = (1.0 - a_r) / b;  // A_r(1) / B-(1) (2.51)
  out.R = {1.0, r1 - 1.0, -r1};
  out.S = {s0, s0};
  out.T = {gamma, -gamma * a_o};
  return true;
}

void SelfTuningTorqueSettings::validate() const {
  if (!(threshold_us >= 0.0) || !std::isfinite(threshold_us))
    input_error("threshold_us", threshold_us, "must be >= 0");
  if (!(max_pulse_width_us > threshold_us) || !std::isfinite(max_pulse_width_us))
    input_error("max_pulse_width_us", max_pulse_width_us, "must be above threshold_us");
  if (!(reference_rise_revolutions >= 0.0) || !std::isfinite(reference_rise_revolutions))
    input_error("reference_rise_revolutions", reference_rise_revolutions, "must be >= 0");
  if (!(observer_rise_revolutions >= 0.0) || !std::isfinite(observer_rise_revolutions))
    input_error("observer_rise_revolutions", observer_rise_revolutions, "must be >= 0");
  if (!(forgetting_factor > 0.0 && forgetting_factor <= 1.0))
    input_error("forgetting_factor", forgetting_factor, "must be in (0, 1]");
  if (!(min_gain_Nm_per_us > 0.0) || !std::isfinite(min_gain_Nm_per_us))
    input_error("min_gain_Nm_per_us", min_gain_Nm_per_us, "must be > 0");
  if (!(initial_gain_Nm_per_us > min_gain_Nm_per_us) || !std::isfinite(initial_gain_Nm_per_us))
    input_error("initial_gain_Nm_per_us", initial_gain_Nm_per_us, "must be above min_gain_Nm_per_us");
  if (!(initial_covariance > 0.0) || !std::isfinite(initial_covariance))
    input_error("initial_covariance", initial_covariance, "must be > 0");
  if (!(max_covariance >= initial_covariance) || !std::isfinite(max_covariance))
    input_error("max_covariance", max_covariance, "must be at least initial_covariance");
  if (min_updates < 0) input_error("min_updates", min_updates, "must be >= 0");
  if (!(off_torque_Nm >= 0.0) || !std::isfinite(off_torque_Nm))
    input_error("off_torque_Nm", off_torque_Nm, "must be >= 0");
  if (!(min_excitation_us >= 0.0) || !std::isfinite(min_excitation_us))
    input_error("min_excitation_us", min_excitation_us, "must be >= 0");
}

SelfTuningTorqueController::SelfTuningTorqueController(const SelfTuningTorqueSettings& settings)
    : s_(validated(settings)),
      a_r_(rise_time_pole(s_.reference_rise_revolutions)),
      a_o_(rise_time_pole(s_.observer_rise_revolutions)),
      rls_(rls_options(s_)),
      rst_(initial_rst(s_), 3) {
  if (!apply(s_.initial_gain_Nm_per_us))
    input_error("initial_gain_Nm_per_us", s_.initial_gain_Nm_per_us, "gives no controller");
  reset(s_.threshold_us);
}

bool SelfTuningTorqueController::apply(double b) noexcept {
  TorqueRst d;
  if (!design_torque_rst(b, a_r_, a_o_, d)) return false;
  static constexpr std::array<double, 1> kDeadBeat{1.0};
  // bumpless: the coefficients change, the histories of r, y and u stay
  if (!rst_.set_coefficients(d.R, d.S, d.T, kDeadBeat, s_.threshold_us, s_.max_pulse_width_us)) return false;
  design_ = d;
  design_gain_ = b;
  return true;
}

void SelfTuningTorqueController::reset(double u0) noexcept {
  const double u = std::clamp(u0, s_.threshold_us, s_.max_pulse_width_us);
  rst_.reset(u, 0.0, 0.0);
  u_prev_ = u;
  stimulating_ = true;
}

double SelfTuningTorqueController::step(double reference_Nm, double measured_Nm) noexcept {
  // (6.7)-(6.9) on the regressor u(k-1) - u_thr; a revolution without stimulation (u(k-1) = 0
  // < u_thr) is outside the model (6.6) and carries no information on b
  const double phi = u_prev_ - s_.threshold_us;
  if (std::isfinite(measured_Nm) && stimulating_) {
    rls_.update(phi, measured_Nm);
    if (phi >= s_.min_excitation_us) ++excited_;
  }
  const double b = rls_.theta(0);
  trusted_ = excited_ >= s_.min_updates && std::isfinite(b) && b > s_.min_gain_Nm_per_us;
  if (trusted_ && apply(b)) {
    ++redesigns_;
  } else {
    ++held_;  // the last accepted design stays (b^ <= min gain, or not enough data yet)
  }
  const bool zero = s_.off_at_zero_reference && !(reference_Nm > 0.0);
  if (zero && !stimulating_) {
    ++off_;  // W_r = 0 and off: the motor alone turns the legs
    return u_prev_;
  }
  if (!stimulating_) {
    // switched on again: a rider at rest at the threshold (what reset(u_thr) starts from); the
    // revolution just ended had no stimulation, its torque is 0 by (6.6)'s premise
    rst_.reset(s_.threshold_us, 0.0, 0.0);
    stimulating_ = true;
    u_prev_ = rst_.step(reference_Nm, 0.0);
    return u_prev_;
  }
  u_prev_ = rst_.step(reference_Nm, measured_Nm);
  if (zero && !(design_gain_ * (rst_.unsaturated_output() - s_.threshold_us) > s_.off_torque_Nm)) {
    // W_r = 0 and the torque has come down along H_r until the model (6.6) predicts less than
    // off_torque_Nm (the pulse width at or near u_thr): the stimulation goes off
    rst_.reset(s_.threshold_us, 0.0, 0.0);
    stimulating_ = false;
    ++off_;
    u_prev_ = 0.0;
  }
  return u_prev_;
}

}  // namespace fesctl::control
