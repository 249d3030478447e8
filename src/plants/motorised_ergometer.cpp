#include "fesctl/plants/motorised_ergometer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fesctl::plants {

namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * std::numbers::pi);
constexpr double kGravity_m_s2 = 9.81;

void require_positive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("ergometer: ") + field + " = " + std::to_string(value) +
                                " must be > 0");
}

int clamp_int(int v, int lo, int hi) noexcept { return std::clamp(v, lo, hi); }

VirtualCyclist on_the_ergometer(const VirtualCyclist& rider, const ErgometerParameters& p) {
  // The ergometer's crank, motor and friction replace the trike and trainer of the rider
  // model; legs and muscles stay.
  CyclistParameters c = rider.parameters();
  c.crank_inertia_kgm2 = p.crank_inertia_kgm2;
  c.static_friction_Nm = 0.0;
  c.nominal_resistance_Nms = 0.0;
  return VirtualCyclist(std::move(c));
}

}  // namespace

void ErgometerParameters::validate() const {
  require_positive("supply_V", supply_V);
  require_positive("armature_resistance_ohm", armature_resistance_ohm);
  require_positive("armature_inductance_H", armature_inductance_H);
  require_positive("motor_constant_Nm_per_A", motor_constant_Nm_per_A);
  require_positive("velocity_constant_estimate_Vs", velocity_constant_estimate_Vs);
  if (!(resistance_estimate_ohm >= 0.0))
    throw std::invalid_argument("ergometer: resistance_estimate_ohm = " + std::to_string(resistance_estimate_ohm) +
                                " must be >= 0");
  require_positive("max_moment_Nm", max_moment_Nm);
  require_positive("crank_inertia_kgm2", crank_inertia_kgm2);
  require_positive("friction_band_rad_s", friction_band_rad_s);
  require_positive("control_step_s", control_step_s);
  require_positive("current_loop_time_constant_s", current_loop_time_constant_s);
  require_positive("speed_gain_Nm_per_rpm", speed_gain_Nm_per_rpm);
  require_positive("speed_integral_time_s", speed_integral_time_s);
  require_positive("moi_inertia_kgm2", moi_inertia_kgm2);
  require_positive("moi_derivative_time_constant_s", moi_derivative_time_constant_s);
  require_positive("sensed_signal_time_constant_s", sensed_signal_time_constant_s);
  require_positive("serial_period_s", serial_period_s);
  require_positive("sector_poll_period_s", sector_poll_period_s);
  require_positive("angle_sensor_period_s", angle_sensor_period_s);
  if (!(duty_cycle_latency_s >= 0.0) || duty_cycle_latency_s > 0.5)
    throw std::invalid_argument("ergometer: duty_cycle_latency_s = " + std::to_string(duty_cycle_latency_s) +
                                " must be in [0, 0.5]");
  double sum = 0.0;
  for (const double s : sector_sizes_deg) {
    require_positive("sector_sizes_deg", s);
    sum += s;
  }
  if (std::abs(sum - 360.0) > 1e-9)
    throw std::invalid_argument("ergometer: sector_sizes_deg sum to " + std::to_string(sum) + ", not 360");
  require_positive("crank_arm_length_m", crank_arm_length_m);
  require_positive("static_compensation_smoothing_rpm", static_compensation_smoothing_rpm);
  require_positive("pedalling_gain_Nm_per_rpm", pedalling_gain_Nm_per_rpm);
  require_positive("pedalling_integral_time_s", pedalling_integral_time_s);
  require_positive("truth.k_ma_Nm", truth.k_ma_Nm);
  require_positive("truth.k_upper_a_Nm", truth.k_upper_a_Nm);
  require_positive("truth.cadence_reference_rpm_per_count", truth.cadence_reference_rpm_per_count);
  if (!(truth.static_friction_Nm <= 0.0) || !(truth.damping_Nms <= 0.0))
    throw std::invalid_argument("ergometer: truth.static_friction_Nm and truth.damping_Nms must be <= 0 (they "
                                "oppose motion in (5.7))");
}

MotorisedErgometer::MotorisedErgometer(ErgometerParameters parameters, std::optional<VirtualCyclist> rider)
    : p_((parameters.validate(), parameters)) {
  if (rider) rider_.emplace(on_the_ergometer(*rider, p_));
  set_moment_of_inertia(50);  // the setting used throughout the thesis (Table 5.2 note)
  set_lower_limit(0);
  set_upper_limit(0);
  set_static_compensation(0);
  last_white_ = white_at(true_angle_deg());
}

void MotorisedErgometer::set_mode(DriveMode mode) noexcept {
  if (mode == mode_) return;
  mode_ = mode;
  current_integral_V_ = duty_ * p_.supply_V;
  speed_integral_Nm_ = 0.0;
}

void MotorisedErgometer::set_cadence_reference(int cad_r) noexcept {
  reference_T_rpm_ = p_.truth.cadence_reference_rpm_per_count * clamp_int(cad_r, -80, 80);
}
void MotorisedErgometer::set_lower_limit(int lb_m) noexcept {
  lower_Nm_ = p_.truth.k_lower_a_Nm * clamp_int(lb_m, 0, 150) + p_.truth.k_lower_b_Nm;  // (5.13)
}
void MotorisedErgometer::set_upper_limit(int ub_m) noexcept {
  upper_Nm_ = p_.truth.k_upper_a_Nm * clamp_int(ub_m, 0, 150);  // (5.12)
}
void MotorisedErgometer::set_moment_of_inertia(int moi) noexcept {
  moi_inertia_kgm2_ = p_.moi_inertia_kgm2 / clamp_int(moi, 1, 250);
}
void MotorisedErgometer::set_static_compensation(int scm) noexcept {
  static_comp_Nm_ = p_.truth.k_ma_Nm * clamp_int(scm, 0, 150) + p_.truth.k_mb_Nm;  // (5.10)
}
void MotorisedErgometer::set_duty_cycle(int gamma_percent) noexcept {
  if (duty_size_ == kDutyQueue) {  // full: drop the oldest
    duty_head_ = (duty_head_ + 1) % kDutyQueue;
    --duty_size_;
  }
  duty_queue_[static_cast<std::size_t>((duty_head_ + duty_size_) % kDutyQueue)] = {
      time_s_ + p_.duty_cycle_latency_s, clamp_int(gamma_percent, -100, 100) / 100.0};
  ++duty_size_;
}
void MotorisedErgometer::set_calibration_weight_kg(double mass_kg) noexcept {
  if (std::isfinite(mass_kg) && mass_kg >= 0.0) weight_kg_ = mass_kg;
}

void MotorisedErgometer::set_pedalling_cadence_rpm(double cadence_rpm) noexcept {
  pedalling_rpm_ = cadence_rpm;
  pedalling_integral_Nm_ = 0.0;
  pedalling_torque_Nm_ = 0.0;
}

void MotorisedErgometer::start(double angle_deg, double cadence_rpm) noexcept {
  const double theta = angle_deg * std::numbers::pi / 180.0;
  if (rider_) {
    rider_->start(theta, cadence_rpm);
  } else {
    theta_rad_ = theta;
    omega_rad_s_ = cadence_rpm / kRpmPerRadS;
  }
  sensed_cadence_rpm_ = cadence_rpm * p_.velocity_constant_estimate_Vs / p_.motor_constant_Nm_per_A;
  moi_filter_rpm_ = sensed_cadence_rpm_;
  duty_ = p_.motor_constant_Nm_per_A * cadence_rpm / kRpmPerRadS / p_.supply_V;
  current_integral_V_ = duty_ * p_.supply_V;
  current_A_ = 0.0;
  last_white_ = white_at(true_angle_deg());
}

double MotorisedErgometer::angle_rad() const noexcept { return rider_ ? rider_->true_crank_angle_rad() : theta_rad_; }
double MotorisedErgometer::cadence_rad_s() const noexcept {
  return rider_ ? rider_->true_cadence_rpm() / kRpmPerRadS : omega_rad_s_;
}
double MotorisedErgometer::true_angle_deg() const noexcept {
  double a = std::fmod(angle_rad() * 180.0 / std::numbers::pi, 360.0);
  return a < 0.0 ? a + 360.0 : a;
}
double MotorisedErgometer::true_cadence_rpm() const noexcept { return cadence_rad_s() * kRpmPerRadS; }

bool MotorisedErgometer::white_at(double angle_deg) const noexcept {
  double a = std::fmod(angle_deg - p_.first_sector_border_deg, 360.0);
  if (a < 0.0) a += 360.0;
  int sector = 5;
  double edge = 0.0;
  for (int i = 0; i < 6; ++i) {
    edge += p_.sector_sizes_deg[static_cast<std::size_t>(i)];
    if (a < edge) {
      sector = i;
      break;
    }
  }
  return (sector % 2 == 0) == p_.first_sector_white;
}

bool MotorisedErgometer::pop_sector_event(SectorEvent& event) noexcept {
  if (event_size_ == 0) return false;
  event = events_[static_cast<std::size_t>(event_head_)];
  event_head_ = (event_head_ + 1) % kEventQueue;
  --event_size_;
  return true;
}

void MotorisedErgometer::control_step(double h, std::span<const ChannelPulse> pulses) noexcept {
  const double omega = cadence_rad_s();
  const double U = p_.supply_V, R = p_.armature_resistance_ohm, L = p_.armature_inductance_H;
  const double km = p_.motor_constant_Nm_per_A;
  // (5.4): the IR-compensated cadence from the applied voltage and the measured current,
  // smoothed by the device.
  const double omega_T_rpm =
      (duty_ * U - current_A_ * p_.resistance_estimate_ohm) / p_.velocity_constant_estimate_Vs * kRpmPerRadS;
  const double sig = 1.0 - std::exp(-h / p_.sensed_signal_time_constant_s);
  sensed_cadence_rpm_ += sig * (omega_T_rpm - sensed_cadence_rpm_);

  if (mode_ == DriveMode::built_in) {
    // Outer PI speed loop on omega_T, output limited to [m_lower, m_upper] (Fig. 5.4),
    // integrating only while unsaturated.
    const double e = reference_T_rpm_ - sensed_cadence_rpm_;
    const double lo = std::min(lower_Nm_, upper_Nm_), hi = std::max(lower_Nm_, upper_Nm_);
    const double unclamped = p_.speed_gain_Nm_per_rpm * e + speed_integral_Nm_;
    const double m_C = std::clamp(unclamped, lo, hi);
    if (unclamped == m_C || (unclamped > hi && e < 0.0) || (unclamped < lo && e > 0.0))
      speed_integral_Nm_ += p_.speed_gain_Nm_per_rpm * h / p_.speed_integral_time_s * e;
    speed_integral_Nm_ = std::clamp(speed_integral_Nm_, lo, hi);
    // Moment-of-inertia emulation: -J_e times the filtered acceleration of omega_T.
    const double a = 1.0 - std::exp(-h / p_.moi_derivative_time_constant_s);
    const double accel_rad_s2 = (sensed_cadence_rpm_ - moi_filter_rpm_) / p_.moi_derivative_time_constant_s / kRpmPerRadS;
    moi_filter_rpm_ += a * (sensed_cadence_rpm_ - moi_filter_rpm_);
    const double m_MoI = -moi_inertia_kgm2_ * accel_rad_s2;
    // Static-friction compensation M^_s sign(omega_T).
    const double m_FC = static_comp_Nm_ * sensed_cadence_rpm_ /
                        (std::abs(sensed_cadence_rpm_) + p_.static_compensation_smoothing_rpm);
    const double m_ref = std::clamp(m_C + m_MoI + m_FC, -p_.max_moment_Nm, p_.max_moment_Nm);
    // Inner PI current loop, pole-zero cancelling (K_p = L / tau_c, K_i = R / tau_c).
    const double e_i = m_ref / km - current_A_;
    const double tau_c = p_.current_loop_time_constant_s;
    const double u_unclamped = L / tau_c * e_i + current_integral_V_;
    const double u = std::clamp(u_unclamped, -U, U);
    if (u == u_unclamped) current_integral_V_ += R / tau_c * h * e_i;
    current_integral_V_ = std::clamp(current_integral_V_, -U, U);
    duty_ = u / U;
  } else {
    while (duty_size_ > 0 && duty_queue_[static_cast<std::size_t>(duty_head_)].first <= time_s_ + 1e-9) {
      duty_command_ = duty_queue_[static_cast<std::size_t>(duty_head_)].second;
      duty_head_ = (duty_head_ + 1) % kDutyQueue;
      --duty_size_;
    }
    duty_ = duty_command_;
  }
  // (5.2)-(5.3) exactly over h with u_a and omega held; the chopper limits the current.
  const double i_ss = (duty_ * U - km * omega) / R;
  current_A_ = i_ss + (current_A_ - i_ss) * std::exp(-h * R / L);
  const double i_max = p_.max_moment_Nm / km;
  current_A_ = std::clamp(current_A_, -i_max, i_max);
  motor_moment_Nm_ = km * current_A_;  // (5.1)
  sensed_moment_Nm_ += sig * (motor_moment_Nm_ - sensed_moment_Nm_);

  // Crank: (5.7) with the rider's legs and muscles when present.
  const double phi = angle_rad();
  load_moment_Nm_ = -weight_kg_ * kGravity_m_s2 * p_.crank_arm_length_m * std::cos(phi);  // (5.9)
  if (std::isfinite(pedalling_rpm_)) {
    const double e = pedalling_rpm_ - omega * kRpmPerRadS;
    pedalling_integral_Nm_ += p_.pedalling_gain_Nm_per_rpm * h / p_.pedalling_integral_time_s * e;
    pedalling_torque_Nm_ = p_.pedalling_gain_Nm_per_rpm * e + pedalling_integral_Nm_;
  }
  // Everything but the Coulomb part of (5.7).
  const double driving =
      motor_moment_Nm_ + load_moment_Nm_ + p_.truth.damping_Nms * omega + pedalling_torque_Nm_;
  const double M_s = p_.truth.static_friction_Nm;  // <= 0
  if (rider_) {
    // The rider's integrator holds the external torque over h, so the Coulomb moment is
    // M_s sign(w) exactly beyond friction_band_rad_s and linear inside it (stable for
    // explicit steps; a sub-stiction torque lets the crank creep below the band).
    const double coulomb = M_s * std::clamp(omega / p_.friction_band_rad_s, -1.0, 1.0);
    rider_->set_external_torque_Nm(driving + coulomb);
    rider_->advance(h, pulses);
  } else {
    // Bare crank: semi-implicit Euler with Karnopp stiction. Moving, the Coulomb moment
    // is M_s sign(w) exactly (5.7); a step that would reverse the speed ends at rest,
    // and at rest the crank stays stuck while |driving| <= |M_s|.
    const double J = p_.crank_inertia_kgm2;
    double next = 0.0;
    if (omega != 0.0) {
      next = omega + h * (driving + M_s * (omega > 0.0 ? 1.0 : -1.0)) / J;
      if ((next > 0.0) != (omega > 0.0)) next = 0.0;
    } else if (std::abs(driving) > -M_s) {
      next = h * (driving + M_s * (driving > 0.0 ? 1.0 : -1.0)) / J;
    }
    omega_rad_s_ = next;
    theta_rad_ += h * omega_rad_s_;
  }
  time_s_ += h;
}

void MotorisedErgometer::sample_signals() noexcept {
  if (time_s_ >= next_serial_s_ - 1e-9) {
    next_serial_s_ += p_.serial_period_s;
    serial_.t_s = time_s_;
    serial_.cadence_raw = clamp_int(static_cast<int>(std::lround(sensed_cadence_rpm_ / 0.5)), -128, 127);
    serial_.moment_raw = clamp_int(
        static_cast<int>(std::lround((sensed_moment_Nm_ - p_.truth.k_mb_Nm) / p_.truth.k_ma_Nm)), -128, 127);
    ++serial_.sequence;
  }
  if (time_s_ >= next_poll_s_ - 1e-9) {
    next_poll_s_ += p_.sector_poll_period_s;
    const bool white = white_at(true_angle_deg());
    if (white != last_white_ && mode_ == DriveMode::built_in && event_size_ < kEventQueue) {
      events_[static_cast<std::size_t>((event_head_ + event_size_) % kEventQueue)] = {time_s_, white};
      ++event_size_;
    }
    last_white_ = white;
  }
  if (time_s_ >= next_angle_s_ - 1e-9) {
    next_angle_s_ += p_.angle_sensor_period_s;
    angle_count_ = static_cast<std::uint8_t>(std::min(255.0, std::floor(true_angle_deg() / (360.0 / 256.0))));
  }
}

void MotorisedErgometer::advance(double dt_s, std::span<const ChannelPulse> pulses) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / p_.control_step_s - 1e-9)));
  const double h = dt_s / n;
  for (int k = 0; k < n; ++k) {
    control_step(h, k == 0 ? pulses : std::span<const ChannelPulse>{});
    sample_signals();
  }
}

}  // namespace fesctl::plants
