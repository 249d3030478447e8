#include "fesctl/control/motor_assisted_cycling.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "fesctl/base/checks.hpp"

namespace fesctl::control {

namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * std::numbers::pi);

const MotorAssistSettings& validated(const MotorAssistSettings& s) {
  s.validate();
  return s;
}

design::RstPolynomials motor_rst(const MotorAssistSettings& s, const MotorCadencePi& pi) {
  design::RstPolynomials p;
  p.R = poly::Polynomial{1.0, -1.0};  // R̄_d = Δ
  p.S = poly::Polynomial{pi.s0, pi.s1};
  p.T = poly::Polynomial{pi.t0};
  p.A_aw = poly::Polynomial{1.0};  // dead-beat windup observer
  p.u_min = s.min_motor_torque_Nm;
  p.u_max = s.max_motor_torque_Nm;
  p.Ts_s = s.model.Ts_s;
  return p;
}

MotorCadencePi designed(const MotorAssistSettings& s, double p) {
  MotorCadencePi pi;
  if (!design_motor_cadence_pi(s.model.pole(), s.model.gain_rpm_per_Nm(), p, pi))
    input_error("cadence_rise_time_s", s.cadence_rise_time_s, "gives no motor cadence controller");
  return pi;
}

}  // namespace

double MotorCadenceModel::pole() const noexcept { return std::exp(-damping_Nms * Ts_s / inertia_kgm2); }

double MotorCadenceModel::gain_rpm_per_Nm() const noexcept {
  return (1.0 - pole()) / damping_Nms * kRpmPerRadS;
}

void MotorCadenceModel::validate() const {
  if (!(inertia_kgm2 > 0.0) || !std::isfinite(inertia_kgm2))
    input_error("inertia_kgm2", inertia_kgm2, "must be > 0");
  if (!(damping_Nms > 0.0) || !std::isfinite(damping_Nms))
    input_error("damping_Nms", damping_Nms, "must be > 0");
  if (!(Ts_s > 0.0) || !std::isfinite(Ts_s)) input_error("Ts_s", Ts_s, "must be > 0");
}

double double_pole_for_rise_time(double rise_time_s, double Ts_s) noexcept {
  return rise_time_s > 0.0 ? std::exp(-2.0 * Ts_s / rise_time_s) : 0.0;
}

bool design_motor_cadence_pi(double a, double b, double p, MotorCadencePi& out) noexcept {
  if (!std::isfinite(b) || !(b > 0.0)) return false;
  if (!(a >= 0.0 && a < 1.0) || !(p >= 0.0 && p < 1.0)) return false;
  // (1 - a q^-1)(1 - q^-1) + b q^-1 (s0 + s1 q^-1) = 1 - 2p q^-1 + p^2 q^-2, coefficient by coefficient
  out.s0 = (1.0 + a - 2.0 * p) / b;
  out.s1 = (p * p - a) / b;
  out.t0 = out.s0 + out.s1;  // T = S(1): unit static gain of the reference model
  return true;
}

bool RevolutionMean::add(double angle_rad, double value) noexcept {
  const bool wrapped = started_ && angle_rad < last_angle_ - std::numbers::pi;
  last_angle_ = angle_rad;
  started_ = true;
  bool closed = false;
  if (wrapped) {
    if (full_ && n_ > 0) {
      mean_ = sum_ / static_cast<double>(n_);
      ++revolutions_;
      closed = true;
    }
    full_ = true;  // a whole revolution starts here
    sum_ = 0.0;
    n_ = 0;
  }
  sum_ += value;
  ++n_;
  return closed;
}

void RevolutionMean::reset() noexcept { *this = RevolutionMean{}; }

void MotorAssistSettings::validate() const {
  model.validate();
  if (!(cadence_rise_time_s >= 0.0) || !std::isfinite(cadence_rise_time_s))
    input_error("cadence_rise_time_s", cadence_rise_time_s, "must be >= 0");
  if (!(max_motor_torque_Nm > min_motor_torque_Nm) || !std::isfinite(max_motor_torque_Nm) ||
      !std::isfinite(min_motor_torque_Nm))
    input_error("max_motor_torque_Nm", max_motor_torque_Nm, "must be above min_motor_torque_Nm");
  if (!(reference_cadence_rpm > 0.0) || !std::isfinite(reference_cadence_rpm))
    input_error("reference_cadence_rpm", reference_cadence_rpm, "must be > 0");
  power.validate();
}

MotorAssistedCycling::MotorAssistedCycling(const MotorAssistSettings& settings)
    : s_(validated(settings)),
      p_(double_pole_for_rise_time(s_.cadence_rise_time_s, s_.model.Ts_s)),
      pi_(designed(s_, p_)),
      motor_(motor_rst(s_, pi_)),
      power_(s_.power) {
  reset(0.0, 0.0);
}

void MotorAssistedCycling::reset(double motor_torque_Nm, double cadence_rpm) noexcept {
  motor_.reset(motor_torque_Nm, cadence_rpm, cadence_rpm);
  power_.reset(s_.power.threshold_us);
  torque_mean_.reset();
  power_mean_.reset();
  throttled_ = false;
  pulse_width_us_ = s_.power.threshold_us;
  last_ = MotorAssistOutput{};
  last_.motor_torque_Nm = motor_.output();
  last_.pulse_width_us = pulse_width_us_;
}

MotorAssistOutput MotorAssistedCycling::step(double reference_rpm, double rider_power_reference_W,
                                             double throttle_us, double cadence_rpm, double angle_rad,
                                             double rider_torque_Nm) noexcept {
  MotorAssistOutput out = last_;
  out.revolution = false;
  out.motor_torque_Nm = motor_.step(reference_rpm, cadence_rpm);  // the fast loop, every period
  const bool closed_torque = torque_mean_.add(angle_rad, rider_torque_Nm);
  power_mean_.add(angle_rad, cadence_rpm / kRpmPerRadS * rider_torque_Nm);  // (6.2)
  const bool throttle = throttle_us >= 0.0;
  if (throttle) {
    pulse_width_us_ = throttle_us;  // Fig. 4.9: the rider's hand sets the intensity
    throttled_ = true;
  } else if (throttled_) {
    power_.reset(s_.power.threshold_us);  // the power loop takes over from rest at the threshold
    throttled_ = false;
    pulse_width_us_ = s_.power.threshold_us;
  }
  if (closed_torque) {
    out.revolution = true;
    out.rider_torque_Nm = torque_mean_.mean();
    out.rider_power_W = power_mean_.mean();
    if (!throttle) {
      const double omega_r = s_.reference_cadence_rpm / kRpmPerRadS;  // rad/s (6.3)
      pulse_width_us_ = power_.step(rider_power_reference_W / omega_r, out.rider_torque_Nm);
    }
  }
  out.pulse_width_us = pulse_width_us_;
  last_ = out;
  return out;
}

}  // namespace fesctl::control
