#include "fesctl/emulator/virtual_crank.hpp"

#include <algorithm>
#include <cmath>

namespace fesctl::emulator {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

void VirtualCrank::deliver_pulse(double current_mA, double pulse_width_us) noexcept {
  const double q_uC = current_mA * pulse_width_us * 1e-3;  // mA * us = nC
  pending_charge_uC_ += q_uC;
  total_charge_uC_ += q_uC;
}

void VirtualCrank::set_passive(bool passive, double speed_rpm) noexcept {
  passive_ = passive;
  passive_speed_rpm_ = speed_rpm;
}

void VirtualCrank::step(double dt_s) noexcept {
  if (!(dt_s > 0.0)) return;
  const double rate = pending_charge_uC_ / dt_s;  // charge rate over this step
  pending_charge_uC_ = 0.0;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / 1e-3)));
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) {
    activation_ += h * (rate - activation_) / p_.activation_time_constant_s;
    const double rider = p_.torque_per_charge_rate * activation_;
    double motor = 0.0;
    if (passive_) {
      const double target = passive_speed_rpm_ * 2.0 * kPi / 60.0;
      motor = std::clamp(p_.motor_gain_Nm_s * (target - omega_rad_s_), -p_.motor_max_Nm,
                         p_.motor_max_Nm);
    }
    const double load = (p_.damping_Nm_s + p_.gear_damping_Nm_s * gear_) * omega_rad_s_ +
                        (omega_rad_s_ > 1e-3 ? p_.friction_Nm
                                             : (omega_rad_s_ < -1e-3 ? -p_.friction_Nm : 0.0));
    const double net = rider + motor - load;
    omega_rad_s_ += h * net / p_.inertia_kg_m2;
    if (!passive_ && rider < p_.friction_Nm && std::abs(omega_rad_s_) < 0.01) omega_rad_s_ = 0.0;
    phi_rad_ = std::fmod(phi_rad_ + h * omega_rad_s_, 2.0 * kPi);
    if (phi_rad_ < 0.0) phi_rad_ += 2.0 * kPi;
    reported_torque_Nm_ = rider - motor;
  }
}

double VirtualCrank::angle_deg() const noexcept { return phi_rad_ * 180.0 / kPi; }
double VirtualCrank::speed_rpm() const noexcept { return omega_rad_s_ * 60.0 / (2.0 * kPi); }

}  // namespace fesctl::emulator
